// Triangle meshes: OFF / PLY / OBJ input through OpenMesh's readers, and our own writers
// (OpenMesh's write coordinates as float).
//
// OpenMesh's importer builds a half-edge mesh and, for faces that would make it non-manifold,
// silently adds copies of their vertices; faces with an invalid vertex index are skipped with a
// message on OpenMesh's omerr stream. Neither is what an evaluation wants (the file's vertices,
// all of its faces, an error for a broken file), so the importer below records the polygons
// exactly as the reader hands them over, with the file's vertex numbering, and OpenMesh's
// messages are captured into the error text instead of going to stderr.

#include <OpenMesh/Core/IO/MeshIO.hh>  // documented order: IO before any mesh type

#include "onering/core/io/mesh_io.hpp"
#include "onering/core/io/ply.hpp"
#include "onering/core/io/point_io.hpp"

#include "io/io_common.hpp"
#include "onering/core/error.hpp"
#include "openmesh_messages.hpp"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <Eigen/Geometry>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>

namespace onering::io {

namespace {

struct DoubleTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};
using OmMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

// OpenMesh's standard importer, recording every vertex the reader creates (in file order) and
// every polygon as the reader passes it, before OpenMesh's manifold repairs.
class RecordingImporter final : public OpenMesh::IO::ImporterT<OmMesh> {
 public:
  using Base = OpenMesh::IO::ImporterT<OmMesh>;
  using Base::add_face;
  explicit RecordingImporter(OmMesh& mesh) : Base(mesh) {}

  OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3f& p) override { return record(Base::add_vertex(p)); }
  OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3d& p) override { return record(Base::add_vertex(p)); }
  OpenMesh::VertexHandle add_vertex() override { return record(Base::add_vertex()); }

  OpenMesh::FaceHandle add_face(const VHandles& indices) override {
    ++faces_seen;
    std::vector<std::uint32_t> polygon;
    polygon.reserve(indices.size());
    for (const OpenMesh::VertexHandle h : indices) {
      const int i = h.idx();
      if (i < 0 || static_cast<std::size_t>(i) >= slot_.size() || slot_[static_cast<std::size_t>(i)] < 0) {
        if (first_bad_face == 0) first_bad_face = faces_seen;
        return OpenMesh::FaceHandle();
      }
      polygon.push_back(static_cast<std::uint32_t>(slot_[static_cast<std::size_t>(i)]));
    }
    if (polygon.size() < 3) {
      if (first_short_face == 0) first_short_face = faces_seen;
      return OpenMesh::FaceHandle();
    }
    polygons.push_back(std::move(polygon));
    return Base::add_face(indices);  // keeps OpenMesh's state consistent for the reader
  }

  std::vector<OpenMesh::VertexHandle> vertices;  // reader-created vertices, file order
  std::vector<std::vector<std::uint32_t>> polygons;
  std::size_t faces_seen = 0, first_bad_face = 0, first_short_face = 0;

 private:
  OpenMesh::VertexHandle record(OpenMesh::VertexHandle h) {
    const auto i = static_cast<std::size_t>(h.idx());
    if (slot_.size() <= i) slot_.resize(i + 1, -1);
    slot_[i] = static_cast<std::int64_t>(vertices.size());
    vertices.push_back(h);
    return h;
  }
  std::vector<std::int64_t> slot_;  // OpenMesh vertex index -> file vertex index, -1 for OpenMesh's copies
};

std::string lower_extension(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// The face count a PLY ("element face N") or OFF (the counts line) header declares, read with our
// own strict scanner; std::nullopt for OBJ, which declares none, or a header we cannot read (the
// vertex reader has already rejected those).
struct FaceCount {
  std::size_t declared = 0;
  std::size_t lines = SIZE_MAX;  // OFF: the face lines present (they are not checked for PLY)
};
std::optional<FaceCount> declared_faces(const std::filesystem::path& file, const std::string& ext) {
  std::FILE* f = std::fopen(file.string().c_str(), "rb");
  if (f == nullptr) return std::nullopt;
  std::string head(65536, '\0');
  head.resize(std::fread(head.data(), 1, head.size(), f));
  std::fclose(f);
  std::istringstream in(head);
  std::string line;
  auto number = [](const std::string& t) -> std::optional<std::size_t> {
    std::size_t v = 0;
    const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || p != t.data() + t.size()) return std::nullopt;
    return v;
  };
  if (ext == ".ply") {
    while (std::getline(in, line)) {
      std::istringstream w(line);
      std::string a, b, c;
      w >> a >> b >> c;
      if (a == "end_header") break;
      if (a == "element" && b == "face") {
        const auto n = number(c);
        return n ? std::optional<FaceCount>(FaceCount{*n}) : std::nullopt;
      }
    }
    return FaceCount{};  // no face element
  }
  if (ext == ".off") {
    // The counts, then every face line must be there: OpenMesh's OFF reader repeats the last face
    // for lines that are missing instead of failing.
    std::ifstream whole(file, std::ios::binary);
    std::vector<std::string> keyword_line, counts;
    std::size_t content_lines = 0;  // non-empty lines after the counts
    while (std::getline(whole, line)) {
      line = line.substr(0, line.find('#'));
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      std::istringstream w(line);
      std::vector<std::string> t;
      for (std::string x; w >> x;) t.push_back(x);
      if (keyword_line.empty()) {
        keyword_line = t;
        if (t.size() > 1) counts.assign(t.begin() + 1, t.end());
      } else if (counts.empty()) {
        counts = t;
      } else {
        ++content_lines;
      }
    }
    if (keyword_line.empty() || counts.size() < 2 ||
        std::find(keyword_line.begin(), keyword_line.end(), "BINARY") != keyword_line.end())
      return std::nullopt;
    const auto nv = number(counts[0]), nf = number(counts[1]);
    if (!nv || !nf) return std::nullopt;
    return FaceCount{*nf, content_lines > *nv ? content_lines - *nv : 0};
  }
  return std::nullopt;
}

// The face lines of an OBJ file, checked before OpenMesh's reader sees them: it asserts (aborts
// the process) on a face without a vertex number, e.g. "f /1 /2 /3" (found by fuzz_read_mesh).
// Each corner must be V, V/T, V//N or V/T/N with V a vertex number (1..count, or negative:
// relative to the vertices before the line), and a face needs at least 3 corners.
void check_obj_faces(const std::string& name, std::string_view data) {
  auto is_blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; };
  auto integer = [](std::string_view t, long long& v) {
    if (!t.empty() && t.front() == '+') t.remove_prefix(1);
    const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    return ec == std::errc() && p == t.data() + t.size() && !t.empty();
  };
  std::vector<std::string_view> lines;
  std::size_t vertices = 0;
  for (std::size_t pos = 0; pos < data.size();) {
    const std::size_t nl = std::min(data.find('\n', pos), data.size());
    std::string_view line = data.substr(pos, nl - pos);
    pos = nl + 1;
    while (!line.empty() && is_blank(line.front())) line.remove_prefix(1);
    lines.push_back(line);
    if (line.size() > 1 && line[0] == 'v' && is_blank(line[1])) ++vertices;
  }
  std::size_t seen = 0;  // vertices before the current line
  for (std::size_t l = 0; l < lines.size(); ++l) {
    const std::string_view line = lines[l];
    if (line.size() > 1 && line[0] == 'v' && is_blank(line[1])) ++seen;
    if (line.empty() || line[0] != 'f' || (line.size() > 1 && !is_blank(line[1]))) continue;
    const std::string at = "line " + std::to_string(l + 1) + ": ";
    std::size_t corners = 0;
    for (std::size_t i = 1; i < line.size();) {
      while (i < line.size() && is_blank(line[i])) ++i;
      if (i >= line.size() || line[i] == '#') break;
      const std::size_t start = i;
      while (i < line.size() && !is_blank(line[i])) ++i;
      const std::string_view corner = line.substr(start, i - start);
      const std::size_t slash = corner.find('/');
      long long v = 0, other = 0;
      bool ok = integer(corner.substr(0, slash), v) && v != 0 &&
                (v > 0 ? static_cast<std::size_t>(v) <= vertices : static_cast<std::size_t>(-v) <= seen);
      if (ok && slash != std::string_view::npos) {
        const std::string_view rest = corner.substr(slash + 1);
        const std::size_t slash2 = rest.find('/');
        const std::string_view t = rest.substr(0, slash2);
        ok = (t.empty() ? slash2 != std::string_view::npos : integer(t, other)) &&
             (slash2 == std::string_view::npos || integer(rest.substr(slash2 + 1), other));
      }
      if (!ok)
        detail::fail(name, at + "face corner '" + detail::quote_token(corner) +
                               "' is not V, V/T, V//N or V/T/N with V a vertex number (1.." +
                               std::to_string(vertices) + " or -1..-" + std::to_string(seen) + ")");
      ++corners;
    }
    if (corners < 3) detail::fail(name, at + "a face needs at least 3 vertices, found " + std::to_string(corners));
  }
}

// An ASCII OFF file as the text OpenMesh's OFF reader reads correctly, after checking its face
// lines; std::nullopt for a binary OFF (OpenMesh reads it itself). OpenMesh's reader
//  - takes a negative or unreadable face size as a huge unsigned one and fills memory reading a
//    face that never ends (found by fuzz_read_mesh: "-1 4/1/1 3/1/1");
//  - reads the file as a stream of numbers, not lines, so a face colour ("3 0 1 2 255 0 0", which
//    the OFF format allows) becomes more faces;
//  - does not skip '#' comments.
// So each declared face must be a line "n i_1 ... i_n [colour]" with 3 <= n <= the vertex count
// and every i in 0..V-1, and OpenMesh gets the text without comments, colours and what follows the
// declared faces.
std::optional<std::string> checked_off_text(const std::string& name, std::string_view data) {
  // NUL separates tokens, as in our vertex reader (which has accepted the vertices by now).
  auto is_blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f' || c == '\0'; };
  auto tokens_of = [&](std::string_view line) {
    std::vector<std::string_view> t;
    line = line.substr(0, line.find('#'));
    for (std::size_t i = 0; i < line.size();) {
      while (i < line.size() && is_blank(line[i])) ++i;
      const std::size_t start = i;
      while (i < line.size() && !is_blank(line[i])) ++i;
      if (i > start) t.push_back(line.substr(start, i - start));
    }
    return t;
  };
  auto count = [](std::string_view t, std::size_t& v) {
    const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    return ec == std::errc() && p == t.data() + t.size() && !t.empty();
  };
  std::size_t vertices = 0, faces = 0, vertex_lines = 0, face_lines = 0;
  int state = 0;  // 0: keyword, 1: counts, 2: vertices, 3: faces
  std::size_t line_no = 0;
  std::string out;
  out.reserve(data.size());
  auto put = [&out](const std::vector<std::string_view>& t, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) {
      out.append(t[k]);
      out.push_back(k + 1 < n ? ' ' : '\n');
    }
  };
  for (std::size_t pos = 0; pos < data.size() && state < 4;) {
    const std::size_t nl = std::min(data.find('\n', pos), data.size());
    const std::string_view line = data.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    const std::vector<std::string_view> t = tokens_of(line);
    if (t.empty()) continue;
    if (state == 0) {
      if (std::find(t.begin(), t.end(), "BINARY") != t.end()) return std::nullopt;  // OpenMesh's binary path
      if (t.size() >= 3) {  // "OFF nv nf ne" on one line
        if (!count(t[1], vertices) || !count(t[2], faces))
          detail::fail(name, "line " + std::to_string(line_no) + ": cannot read the vertex and face counts");
        state = 2;
      } else {
        state = 1;
      }
      put(t, t.size());
    } else if (state == 1) {
      // Never hand OpenMesh a header we cannot read: it reserves memory for whatever it parses.
      if (t.size() < 2 || !count(t[0], vertices) || !count(t[1], faces))
        detail::fail(name, "line " + std::to_string(line_no) + ": cannot read the vertex and face counts");
      state = 2;
      put(t, t.size());
    } else if (state == 2) {
      put(t, t.size());
      if (++vertex_lines == vertices) state = 3;
    } else {
      const std::string at = "line " + std::to_string(line_no) + ": ";
      std::size_t n = 0;
      if (!count(t[0], n) || n < 3 || n > vertices)
        detail::fail(name, at + "a face must start with its vertex count, 3.." + std::to_string(vertices) + ", not '" +
                               detail::quote_token(t[0]) + "'");
      if (t.size() < n + 1)
        detail::fail(name, at + "a face of " + std::to_string(n) + " vertices lists " + std::to_string(t.size() - 1));
      for (std::size_t k = 1; k <= n; ++k) {
        std::size_t v = 0;
        if (!count(t[k], v) || v >= vertices)
          detail::fail(name, at + "face vertex '" + detail::quote_token(t[k]) + "' is not a vertex number (0.." +
                                 std::to_string(vertices - 1) + ")");
      }
      put(t, n + 1);
      if (++face_lines == faces) state = 4;
    }
    if (state == 2 && vertices == 0) state = 3;
    if (state == 3 && faces == 0) state = 4;
  }
  return out;
}

}  // namespace

TriangleSoup read_mesh(const std::filesystem::path& file) {
  const std::string name = file.string();
  const std::string ext = lower_extension(file);
  if (ext != ".off" && ext != ".ply" && ext != ".obj")
    detail::fail(name, "unsupported mesh format '" + ext + "' (expected .off, .ply or .obj)");
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) detail::fail(name, "cannot open file: No such file or directory");
  if (!std::filesystem::is_regular_file(file, ec)) detail::fail(name, "cannot open file: not a regular file");
  if (std::filesystem::file_size(file, ec) == 0) detail::fail(name, "file is empty");
  {
    std::FILE* f = std::fopen(name.c_str(), "rb");
    if (f == nullptr) detail::fail(name, std::string("cannot open file: ") + std::strerror(errno));
    std::fclose(f);
  }

  // Vertices with our own strict reader: double precision, and a precise error (file, line,
  // element) for truncated or malformed vertex data, which OpenMesh's readers do not always
  // detect. OpenMesh then reads the faces; both must agree on the vertices.
  io::ReadResult exact = io::read_points(file);
  if (ext == ".obj") check_obj_faces(name, detail::load_file(file).view());
  const std::optional<std::string> off_text =
      ext == ".off" ? checked_off_text(name, detail::load_file(file).view()) : std::nullopt;
  const std::optional<FaceCount> faces = declared_faces(file, ext);

  OmMesh om;
  RecordingImporter importer(om);
  bool ok = false;
  std::string message;
  {
    onering::detail::OpenMeshMessages capture;
    OpenMesh::IO::Options options;
    if (off_text) {
      std::istringstream in(*off_text);
      ok = OpenMesh::IO::IOManager().read(in, "off", importer, options);
    } else {
      ok = OpenMesh::IO::IOManager().read(name, importer, options);
    }
    message = capture.first_message();
  }
  const std::string because = message.empty() ? "" : " (OpenMesh: " + message + ")";
  if (!ok) detail::fail(name, "cannot read the mesh: not a valid " + ext.substr(1) + " file" + because);
  if (importer.vertices.size() != exact.points.size())
    detail::fail(name, "OpenMesh read " + std::to_string(importer.vertices.size()) + " vertices, the file has " +
                           std::to_string(exact.points.size()) + " (malformed file)");
  for (std::size_t i = 0; i < importer.vertices.size(); ++i) {
    const OmMesh::Point& p = om.point(importer.vertices[i]);
    const Eigen::Vector3d& q = exact.points.positions[i];
    const Eigen::Vector3d d(p[0] - q.x(), p[1] - q.y(), p[2] - q.z());
    if (!(d.lpNorm<Eigen::Infinity>() <= 1e-6 * q.lpNorm<Eigen::Infinity>() + 1e-30))  // OpenMesh parses floats
      detail::fail(name, "vertex " + std::to_string(i) + ": OpenMesh read a different position (malformed file)");
  }
  if (importer.first_bad_face != 0)
    detail::fail(name, "face " + std::to_string(importer.first_bad_face) +
                           ": refers to a vertex that does not exist (truncated or malformed file?)");
  if (importer.first_short_face != 0)
    detail::fail(name, "face " + std::to_string(importer.first_short_face) + ": fewer than 3 vertices");
  if (faces && faces->lines < faces->declared)
    detail::fail(name, "the header declares " + std::to_string(faces->declared) + " faces but the file has " +
                           std::to_string(faces->lines) + " face lines (truncated file?)");
  if (faces && importer.faces_seen != faces->declared)
    detail::fail(name, "the header declares " + std::to_string(faces->declared) + " faces, OpenMesh read " +
                           std::to_string(importer.faces_seen) + " (malformed file?)");
  if (importer.polygons.empty()) detail::fail(name, "mesh has no faces (a point cloud? use it as points instead)");
  TriangleSoup soup = triangulate_polygons(std::move(exact.points.positions), importer.polygons);
  soup.precision = exact.points.precision;
  return soup;
}

// ---------------------------------------------------------------------------------------------
// Writers

namespace {

void check_soup(const std::string& name, const TriangleSoup& soup, const MeshWriteOptions& o) {
  const std::size_t n = soup.positions.size();
  for (std::size_t f = 0; f < soup.faces.size(); ++f)
    for (const std::uint32_t v : soup.faces[f])
      if (v >= n)
        writer_argument_error(name, "face " + std::to_string(f) + ": vertex index " + std::to_string(v) + " out of range (" +
                               std::to_string(n) + " vertices)");
  if (o.vertex_normals != nullptr && o.vertex_normals->size() != n)
    writer_argument_error(name, "vertex normals have " + std::to_string(o.vertex_normals->size()) + " entries, expected " +
                           std::to_string(n));
}

// Shortest round-trip text of a coordinate in the soup's precision.
char* put_number(char* p, double v, Precision precision) {
  return precision == Precision::Float32 ? std::to_chars(p, p + 32, static_cast<float>(v)).ptr
                                         : std::to_chars(p, p + 32, v).ptr;
}

// " x y z" (each number after a blank).
char* put_vec(char* p, const Eigen::Vector3d& v, Precision precision) {
  for (int c = 0; c < 3; ++c) {
    *p++ = ' ';
    p = put_number(p, v[c], precision);
  }
  return p;
}

void write_off(detail::OutputBuffer& out, const TriangleSoup& s, const std::vector<Eigen::Vector3d>* normals) {
  out.write(normals ? "NOFF\n" : "OFF\n");
  out.write(std::to_string(s.positions.size()) + " " + std::to_string(s.faces.size()) + " 0\n");
  for (std::size_t i = 0; i < s.positions.size(); ++i) {
    char* const start = out.room(256);
    char* p = put_number(start, s.positions[i].x(), s.precision);
    for (int c = 1; c < 3; ++c) {
      *p++ = ' ';
      p = put_number(p, s.positions[i][c], s.precision);
    }
    if (normals) p = put_vec(p, (*normals)[i], Precision::Float32);
    *p++ = '\n';
    out.advance(static_cast<std::size_t>(p - start));
  }
  for (const auto& f : s.faces) {
    char* const start = out.room(64);
    char* p = start;
    *p++ = '3';
    for (const std::uint32_t v : f) {
      *p++ = ' ';
      p = std::to_chars(p, p + 11, v).ptr;
    }
    *p++ = '\n';
    out.advance(static_cast<std::size_t>(p - start));
  }
}

void write_obj(detail::OutputBuffer& out, const TriangleSoup& s, const std::vector<Eigen::Vector3d>* normals) {
  out.write("# generated by onering\n");
  for (const Eigen::Vector3d& v : s.positions) {
    char* const start = out.room(128);
    char* p = start;
    *p++ = 'v';
    p = put_vec(p, v, s.precision);
    *p++ = '\n';
    out.advance(static_cast<std::size_t>(p - start));
  }
  if (normals)
    for (const Eigen::Vector3d& n : *normals) {
      char* const start = out.room(128);
      char* p = start;
      *p++ = 'v';
      *p++ = 'n';
      p = put_vec(p, n, Precision::Float32);
      *p++ = '\n';
      out.advance(static_cast<std::size_t>(p - start));
    }
  for (const auto& f : s.faces) {
    char* const start = out.room(80);
    char* p = start;
    *p++ = 'f';
    for (const std::uint32_t v : f) {
      *p++ = ' ';
      p = std::to_chars(p, p + 11, v + 1).ptr;
      if (normals) {
        *p++ = '/';
        *p++ = '/';
        p = std::to_chars(p, p + 11, v + 1).ptr;
      }
    }
    *p++ = '\n';
    out.advance(static_cast<std::size_t>(p - start));
  }
}

char* put_float_le(char* p, double v) {
  const auto f = static_cast<float>(v);
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  for (int b = 0; b < 4; ++b) *p++ = static_cast<char>((u >> (8 * b)) & 0xffu);
  return p;
}

void write_stl(detail::OutputBuffer& out, const TriangleSoup& s) {
  std::string header = "binary STL generated by onering";
  header.resize(80, ' ');
  out.write(header);
  char* p = out.room(4);
  const auto count = static_cast<std::uint32_t>(s.faces.size());
  for (int b = 0; b < 4; ++b) p[b] = static_cast<char>((count >> (8 * b)) & 0xffu);
  out.advance(4);
  for (const auto& f : s.faces) {
    const Eigen::Vector3d& a = s.positions[f[0]];
    const Eigen::Vector3d& b = s.positions[f[1]];
    const Eigen::Vector3d& c = s.positions[f[2]];
    Eigen::Vector3d n = (b - a).cross(c - a);
    const double len = n.norm();
    n = len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
    char* const start = out.room(50);
    char* q = start;
    for (const Eigen::Vector3d* v : std::initializer_list<const Eigen::Vector3d*>{&n, &a, &b, &c})
      for (int k = 0; k < 3; ++k) q = put_float_le(q, (*v)[k]);
    *q++ = 0;
    *q++ = 0;
    out.advance(50);
  }
}

}  // namespace

bool is_mesh_extension(const std::filesystem::path& file) {
  const std::string ext = lower_extension(file);
  return ext == ".ply" || ext == ".off" || ext == ".obj" || ext == ".stl";
}

void write_mesh(const std::filesystem::path& file, const TriangleSoup& soup, const MeshWriteOptions& options) {
  const std::string name = file.string();
  const std::string ext = lower_extension(file);
  if (!is_mesh_extension(file))
    detail::fail(name,
                 "unsupported mesh format '" + detail::quote_token(ext) + "' (expected .ply, .off, .obj or .stl)");
  check_soup(name, soup, options);
  if (soup.positions.size() > std::numeric_limits<std::uint32_t>::max() ||
      soup.faces.size() > std::numeric_limits<std::uint32_t>::max())
    writer_argument_error(name, "more than 2^32 - 1 vertices or faces");
  if (ext == ".ply") {
    PlyElementOut vertex{"vertex", soup.positions.size(), {}, {}};
    add_position_columns(vertex, soup.positions, soup.precision);
    if (options.vertex_normals) add_normal_columns(vertex, *options.vertex_normals);
    PlyElementOut face{"face", soup.faces.size(), {}, {}};
    static const std::uint32_t kNone = 0;
    face.list.fixed_size = 3;
    face.list.indices = soup.faces.empty() ? &kNone : soup.faces.front().data();
    WriteOptions wo;
    wo.ascii = options.ascii;
    write_ply(file, {vertex, face}, wo);
    return;
  }
  detail::write_atomically(file, [&](detail::OutputBuffer& out) {
    if (ext == ".off")
      write_off(out, soup, options.vertex_normals);
    else if (ext == ".obj")
      write_obj(out, soup, options.vertex_normals);
    else
      write_stl(out, soup);
  });
}

void write_mesh(const std::filesystem::path& file, const Mesh& mesh, bool with_normals, Precision precision,
                bool ascii) {
  TriangleSoup soup = soup_from_mesh(mesh);
  soup.precision = precision;
  std::vector<Eigen::Vector3d> normals;
  MeshWriteOptions o;
  o.ascii = ascii;
  if (with_normals) {
    normals.reserve(mesh.n_vertices());
    for (const auto vh : mesh.vertices()) {
      const Mesh::Normal& n = mesh.normal(vh);
      normals.emplace_back(n[0], n[1], n[2]);
    }
    o.vertex_normals = &normals;
  }
  write_mesh(file, soup, o);
}

}  // namespace onering::io
