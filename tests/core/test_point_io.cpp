#include "onering/analysis/io/analysis_io.hpp"
#include "onering/core/error.hpp"
#include "onering/core/io/point_io.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <sys/resource.h>
#include <bit>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>

// Expected files below are built byte by byte in this file, independently of the library.
static_assert(std::endian::native == std::endian::little, "the hand-built binary files assume a little-endian host");

namespace onering {
namespace {

namespace fs = std::filesystem;
using io::read_points;
using io::ReadOptions;
using io::ReadResult;
using test::read_file;
using test::TempDir;
using test::write_file;

// ---------------------------------------------------------------------------------------------
// Helpers

template <class T>
void put_le(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  s.append(b, sizeof(T));
}

template <class T>
void put_be(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  for (std::size_t i = sizeof(T); i-- > 0;) s += b[i];
}

template <class T>
T get_le(const std::string& s, std::size_t& offset) {
  T v;
  std::memcpy(&v, s.data() + offset, sizeof(T));
  offset += sizeof(T);
  return v;
}

/// Header (through "end_header\n") and body of a written PLY file.
std::pair<std::string, std::string> split_ply(const std::string& bytes) {
  const std::size_t p = bytes.find("end_header\n");
  if (p == std::string::npos) return {bytes, ""};
  return {bytes.substr(0, p + 11), bytes.substr(p + 11)};
}

/// Runs f and returns the InputError message; fails the test if f throws nothing or something else.
template <class F>
std::string input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos) << "message must be one line: " << m;
    return m;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected InputError, nothing was thrown";
  return {};
}

std::string read_error(const fs::path& file, const ReadOptions& options = {}) {
  return input_error([&] { (void)read_points(file, options); });
}

testing::AssertionResult contains(const std::string& text, const std::string& fragment) {
  if (text.find(fragment) != std::string::npos) return testing::AssertionSuccess();
  return testing::AssertionFailure() << "'" << text << "' does not contain '" << fragment << "'";
}

/// v rounded to float precision, as a float PLY property stores it.
double as_float(double v) {
  // volatile: GCC 12.2's SLP vectoriser (-O2 and up) drops the double -> float -> double round
  // trip when two neighbouring components are converted in a loop, so the rounding is forced.
  volatile float f = static_cast<float>(v);
  return f;
}
Eigen::Vector3d as_float(const Eigen::Vector3d& v) { return {as_float(v.x()), as_float(v.y()), as_float(v.z())}; }

/// A PointAnalysis for n points with ring i = {i+1, i+2, ..., i+(i % 5)} (mod n) and varied values.
PointAnalysis make_analysis(std::size_t n) {
  PointAnalysis a;
  a.resize(n);
  a.rings.offsets.assign(1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    a.normals[i] = Eigen::Vector3d(std::cos(0.1 * static_cast<double>(i)), std::sin(0.1 * static_cast<double>(i)), 0.5)
                       .normalized();
    a.shape[i] = static_cast<ShapeClass>(i % kShapeClassCount);
    a.feature_size[i] = 0.25 * static_cast<double>(i);
    a.confidence[i] = 1.0 / static_cast<double>(i + 1);
    a.noise_score[i] = 0.5 + static_cast<double>(i);
    a.ring_score[i] = 2.0 * static_cast<double>(i);
    for (std::size_t k = 1; k <= i % 5; ++k) a.rings.indices.push_back(static_cast<std::uint32_t>((i + k) % n));
    a.rings.offsets.push_back(static_cast<std::uint32_t>(a.rings.indices.size()));
  }
  return a;
}

PointSet make_points(std::size_t n, Precision precision, std::uint64_t seed) {
  PointSet p;
  p.positions = test::random_cloud(n, seed);
  for (auto& q : p.positions) q = 1e3 * q + Eigen::Vector3d(4.5e6, -3.2e5, 12.0);
  p.precision = precision;
  return p;
}

// ---------------------------------------------------------------------------------------------
// PLY reading

TEST(PlyReader, ReadsAsciiFloatVerticesAndNormalsSkippingOtherPropertiesListsAndFaces) {
  TempDir dir;
  write_file(dir / "a.ply",
             "ply\n"
             "format ascii 1.0\n"
             "comment hand-written\n"
             "element vertex 3\n"
             "property float x\n"
             "property float y\n"
             "property float z\n"
             "property uchar red\n"
             "property float nx\n"
             "property float ny\n"
             "property float nz\n"
             "property list uchar int extra\n"
             "element face 1\n"
             "property list uchar int vertex_indices\n"
             "end_header\n"
             "0.5 1 2 255 0 0 1 2 7 8\n"
             "-1.25 3e2 4 0 0 1 0 0\n"
             "0.1 0 0 9 1 0 0 1 5\n"
             "3 0 1 2\n");
  const ReadResult r = read_points(dir / "a.ply");
  EXPECT_EQ(r.format, "ply-ascii");
  EXPECT_EQ(r.points.precision, Precision::Float32);
  ASSERT_EQ(r.points.size(), 3u);
  ASSERT_TRUE(r.points.has_normals());
  EXPECT_EQ(r.points.positions[0], Eigen::Vector3d(0.5, 1, 2));
  EXPECT_EQ(r.points.positions[1], Eigen::Vector3d(-1.25, 300, 4));
  EXPECT_EQ(r.points.positions[2], Eigen::Vector3d(as_float(0.1), 0, 0));  // a float property
  EXPECT_EQ(r.points.normals[0], Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(r.points.normals[1], Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(r.points.normals[2], Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(r.dropped_invalid, 0u);
}

/// A big-endian file: double x y z nx ny nz (plus a uchar), with list-property elements before
/// and/or after the vertex element.
std::string big_endian_ply(const std::vector<Eigen::Vector3d>& p, const std::vector<Eigen::Vector3d>& n,
                           bool face_before, bool strips_after) {
  std::string s = "ply\nformat binary_big_endian 1.0\n";
  if (face_before) s += "element face 2\nproperty uchar flags\nproperty list uchar int vertex_indices\n";
  s += "element vertex " + std::to_string(p.size()) +
       "\nproperty double x\nproperty double y\nproperty double z\nproperty uchar quality\n"
       "property double nx\nproperty double ny\nproperty double nz\n";
  if (strips_after) s += "element tristrips 1\nproperty list int int vertex_indices\nproperty short tag\n";
  s += "end_header\n";
  if (face_before) {
    put_be<std::uint8_t>(s, 7);
    put_be<std::uint8_t>(s, 3);
    for (int i : {0, 1, 2}) put_be<std::int32_t>(s, i);
    put_be<std::uint8_t>(s, 8);
    put_be<std::uint8_t>(s, 4);
    for (int i : {2, 1, 0, 1}) put_be<std::int32_t>(s, i);
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (int c = 0; c < 3; ++c) put_be<double>(s, p[i][c]);
    put_be<std::uint8_t>(s, 200);
    for (int c = 0; c < 3; ++c) put_be<double>(s, n[i][c]);
  }
  if (strips_after) {
    put_be<std::int32_t>(s, 5);
    for (int i : {0, 1, 2, 0, 1}) put_be<std::int32_t>(s, i);
    put_be<std::int16_t>(s, -2);
  }
  return s;
}

TEST(PlyReader, ReadsHandCraftedBigEndianDoublesWithListElementsBeforeAndAfterTheVertices) {
  const std::vector<Eigen::Vector3d> p = {
      {4.5e6 + 0.123456789, -2.5, 1e-300}, {0.1, 0.2, 0.3}, {-7.0, 8.0, std::numbers::pi}};
  const std::vector<Eigen::Vector3d> n = {{0, 0, 1}, {0.6, 0.8, 0}, {-1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0}};
  for (const auto& [before, after] : {std::pair{true, false}, std::pair{false, true}, std::pair{true, true}}) {
    SCOPED_TRACE(testing::Message() << "face before: " << before << ", tristrips after: " << after);
    TempDir dir;
    write_file(dir / "be.ply", big_endian_ply(p, n, before, after));
    const ReadResult r = read_points(dir / "be.ply");
    EXPECT_EQ(r.format, "ply-binary-be");
    EXPECT_EQ(r.points.precision, Precision::Float64);
    ASSERT_EQ(r.points.size(), 3u);
    ASSERT_TRUE(r.points.has_normals());
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(r.points.positions[i], p[i]) << "point " << i;
      EXPECT_EQ(r.points.normals[i], n[i]) << "point " << i;
    }
  }
}

TEST(PlyReader, ReadsLittleEndianCoordinatesOfEveryNumericType) {
  struct Case {
    const char* name;
    std::size_t size;
    bool is_signed;
    bool is_float;
  };
  const Case cases[] = {
      {"char", 1, true, false},  {"int8", 1, true, false},   {"uchar", 1, false, false},  {"uint8", 1, false, false},
      {"short", 2, true, false}, {"int16", 2, true, false},  {"ushort", 2, false, false}, {"uint16", 2, false, false},
      {"int", 4, true, false},   {"int32", 4, true, false},  {"uint", 4, false, false},   {"uint32", 4, false, false},
      {"float", 4, true, true},  {"float32", 4, true, true}, {"double", 8, true, true},   {"float64", 8, true, true}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::vector<Eigen::Vector3d> expected = {
        {1, 2, 100}, {c.is_signed ? -3.0 : 3.0, 0, 127}, {c.is_float ? 0.5 : 5.0, 9, 10}};
    std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex 3\n";
    for (const char* axis : {"x", "y", "z"}) s += std::string("property ") + c.name + " " + axis + "\n";
    s += "end_header\n";
    for (const auto& q : expected)
      for (int k = 0; k < 3; ++k) {
        const double v = q[k];
        if (c.is_float && c.size == 4)
          put_le<float>(s, static_cast<float>(v));
        else if (c.is_float)
          put_le<double>(s, v);
        else if (c.size == 1)
          c.is_signed ? put_le<std::int8_t>(s, static_cast<std::int8_t>(v))
                      : put_le<std::uint8_t>(s, static_cast<std::uint8_t>(v));
        else if (c.size == 2)
          c.is_signed ? put_le<std::int16_t>(s, static_cast<std::int16_t>(v))
                      : put_le<std::uint16_t>(s, static_cast<std::uint16_t>(v));
        else
          c.is_signed ? put_le<std::int32_t>(s, static_cast<std::int32_t>(v))
                      : put_le<std::uint32_t>(s, static_cast<std::uint32_t>(v));
      }
    TempDir dir;
    write_file(dir / "t.ply", s);
    const ReadResult r = read_points(dir / "t.ply");
    EXPECT_EQ(r.format, "ply-binary-le");
    EXPECT_EQ(r.points.precision, c.is_float && c.size == 4 ? Precision::Float32 : Precision::Float64);
    EXPECT_EQ(r.points.positions, expected);
    EXPECT_FALSE(r.points.has_normals());
  }
}

TEST(PlyReader, AcceptsNormalXyzNamesAndCrLfHeaderLines) {
  TempDir dir;
  write_file(dir / "n.ply",
             "ply\r\nformat ascii 1.0\r\nelement vertex 2\r\nproperty double x\r\nproperty double y\r\n"
             "property double z\r\nproperty double normal_x\r\nproperty double normal_y\r\nproperty double normal_z\r\n"
             "end_header\r\n1 2 3 0 0 1\r\n4 5 6 1 0 0\r\n");
  const ReadResult r = read_points(dir / "n.ply");
  ASSERT_EQ(r.points.size(), 2u);
  ASSERT_TRUE(r.points.has_normals());
  EXPECT_EQ(r.points.positions[1], Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(r.points.normals[1], Eigen::Vector3d(1, 0, 0));
}

std::string float_xyz_binary_header(std::size_t n) {
  return "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(n) +
         "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
}

TEST(PlyReader, RejectsTruncatedBinaryDataNamingTheVertexAndByteCounts) {
  TempDir dir;
  std::string s = float_xyz_binary_header(10);
  for (int i = 0; i < 66 / 4; ++i) put_le<float>(s, 1.0F);  // 5.5 of 10 vertices of 12 bytes
  write_file(dir / "scan.ply", s);
  EXPECT_EQ(read_error(dir / "scan.ply"),
            (dir / "scan.ply").string() +
                ": vertex 5: truncated binary data (file ends after 64 of 120 bytes of element vertex)");
}

TEST(PlyReader, RejectsATruncatedBinaryFaceList) {
  TempDir dir;
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < 3; ++i) put_le<float>(s, 0.0F);
  put_le<std::uint8_t>(s, 3);
  for (int i = 0; i < 3; ++i) put_le<std::int32_t>(s, 0);
  put_le<std::uint8_t>(s, 3);
  put_le<std::int32_t>(s, 0);  // the second face ends after one of its three indices
  write_file(dir / "mesh.ply", s);
  const std::string m = read_error(dir / "mesh.ply");
  EXPECT_TRUE(contains(m, (dir / "mesh.ply").string() + ": face 1: truncated binary data")) << m;
}

TEST(PlyReader, RejectsBinaryDataAfterTheLastElement) {
  TempDir dir;
  std::string s = float_xyz_binary_header(1);
  for (int i = 0; i < 3; ++i) put_le<float>(s, 1.0F);
  s += "junk";
  write_file(dir / "extra.ply", s);
  EXPECT_EQ(read_error(dir / "extra.ply"),
            (dir / "extra.ply").string() + ": after element vertex: 4 bytes of unexpected data at the end of the file");
}

TEST(PlyReader, RejectsAsciiFilesWithFewerOrMoreVertexLinesThanDeclared) {
  TempDir dir;
  const std::string head = "ply\nformat ascii 1.0\nelement vertex ";
  const std::string props = "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  write_file(dir / "few.ply", head + "4" + props + "1 2 3\n4 5 6\n7 8 9\n");
  EXPECT_EQ(read_error(dir / "few.ply"),
            (dir / "few.ply").string() + ": header: element vertex count 4 but 3 data lines");
  write_file(dir / "more.ply", head + "2" + props + "1 2 3\n4 5 6\n7 8 9\n\n");
  EXPECT_EQ(read_error(dir / "more.ply"),
            (dir / "more.ply").string() + ": header: element vertex count 2 but 3 data lines");
}

TEST(PlyReader, RejectsAsciiRowsWithWrongValueCountsOrNonNumericValues) {
  TempDir dir;
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  write_file(dir / "cols.ply", head + "1 2 3\n4 5 6 7\n");
  EXPECT_EQ(read_error(dir / "cols.ply"),
            (dir / "cols.ply").string() + ": vertex 1 (line 9): expected 3 values, found 4");
  write_file(dir / "short.ply", head + "1 2\n4 5 6\n");
  EXPECT_EQ(read_error(dir / "short.ply"),
            (dir / "short.ply").string() + ": vertex 0 (line 8): expected 3 values, found 2");
  write_file(dir / "tok.ply", head + "1 2 3\n4 1.0abc 6\n");
  EXPECT_EQ(read_error(dir / "tok.ply"),
            (dir / "tok.ply").string() + ": vertex 1 (line 9): y: non-numeric token '1.0abc'");
}

TEST(PlyReader, RejectsMalformedHeadersNamingTheProblem) {
  const std::string v3 = "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n";
  const std::pair<std::string, std::string> cases[] = {
      {"PLY\nformat ascii 1.0\n" + v3 + "end_header\n0 0 0\n", "header: not a PLY file (the first line is not 'ply')"},
      {"ply\nformat ascii 1.0\n" + v3 + "0 0 0\n", "header: line 7: unknown keyword '0'"},
      {"ply\nformat ascii 1.0\n" + v3, "header: no 'end_header' line"},
      {"ply\nformat ascii 2.0\n" + v3 + "end_header\n0 0 0\n", "header: line 2: expected 'format ascii 1.0'"},
      {"ply\nformat text 1.0\n" + v3 + "end_header\n0 0 0\n",
       "header: line 2: unknown format 'text' (expected ascii, binary_little_endian or binary_big_endian)"},
      {"ply\n" + v3 + "end_header\n0 0 0\n", "header: no 'format' line"},
      {"ply\nformat ascii 1.0\nproperty float x\nend_header\n", "header: line 3: property before any element"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty real x\nend_header\n0\n",
       "header: line 4: unknown property type 'real'"},
      {"ply\nformat ascii 1.0\nelement vertex -1\nend_header\n",
       "header: line 3: element vertex: count '-1' is not a non-negative integer"},
      {"ply\nformat ascii 1.0\nelement face 1\nproperty list float int vertex_indices\nend_header\n1 0\n",
       "header: line 4: list count type 'float' is not an integer PLY type"},
      {"ply\nformat ascii 1.0\nelement point 1\nproperty float x\nend_header\n0\n", "header: no 'vertex' element"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n",
       "header: element vertex has no property z"},
      {"ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
       "no points"},
  };
  int i = 0;
  for (const auto& [text, expected] : cases) {
    TempDir dir;
    const fs::path file = dir / (std::to_string(i++) + "h.ply");  // not "h" + ...: GCC 12 -Wrestrict false positive
    write_file(file, text);
    EXPECT_EQ(read_error(file), file.string() + ": " + expected);
  }
}

TEST(PlyReader, NanOrInfiniteValuesAreRejectedOrDroppedWithTheirNormals) {
  TempDir dir;
  write_file(dir / "c.ply",
             "ply\nformat ascii 1.0\nelement vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
             "property float nx\nproperty float ny\nproperty float nz\nend_header\n"
             "1 1 1 0 0 1\nnan 2 2 0 0 1\n3 3 3 inf 0 0\n4 4 4 0 1 0\n");
  EXPECT_EQ(read_error(dir / "c.ply"),
            (dir / "c.ply").string() +
                ": vertex 1 (line 12): coordinate is NaN or infinite (use --drop-invalid to drop such points)");
  const ReadResult r = read_points(dir / "c.ply", {.drop_invalid = true});
  EXPECT_EQ(r.dropped_invalid, 2u);
  ASSERT_EQ(r.points.size(), 2u);
  ASSERT_EQ(r.points.normals.size(), 2u);
  EXPECT_EQ(r.points.positions[0], Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(r.points.positions[1], Eigen::Vector3d(4, 4, 4));
  EXPECT_EQ(r.points.normals[1], Eigen::Vector3d(0, 1, 0));

  // Binary: an infinite normal with a valid position.
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nproperty float nx\nproperty float ny\nproperty float nz\nend_header\n";
  for (float v : {1.F, 2.F, 3.F, 0.F, 0.F, 1.F, 4.F, 5.F, 6.F, 0.F, std::numeric_limits<float>::infinity(), 0.F})
    put_le<float>(s, v);
  write_file(dir / "n.ply", s);
  EXPECT_EQ(
      read_error(dir / "n.ply"),
      (dir / "n.ply").string() + ": vertex 1: normal is NaN or infinite (use --drop-invalid to drop such points)");
}

// ---------------------------------------------------------------------------------------------
// PLY writing

TEST(PlyWriter, Float64BinaryAndAsciiRoundTripsAreExactForLargeCoordinates) {
  PointSet p = make_points(2000, Precision::Float64, 17);
  p.positions[0] = {4.5e6 + 0.123456789, -4.5e6 - 0.123456789, 1e-310};
  p.positions[1] = {std::nextafter(1.0, 2.0), -0.0, 5e-324};
  std::vector<Eigen::Vector3d> normals = test::sphere_points(p.size(), 1.0, 3);
  for (const bool ascii : {false, true}) {
    SCOPED_TRACE(ascii ? "ascii" : "binary");
    TempDir dir;
    io::PointTable table;
    table.positions = &p.positions;
    table.normals = &normals;
    io::write_point_ply(dir / "out.ply", table, {.ascii = ascii});
    const ReadResult r = read_points(dir / "out.ply");
    EXPECT_EQ(r.format, ascii ? "ply-ascii" : "ply-binary-le");
    EXPECT_EQ(r.points.precision, Precision::Float64);
    ASSERT_EQ(r.points.size(), p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      ASSERT_EQ(r.points.positions[i], p.positions[i]) << "point " << i;
      ASSERT_EQ(r.points.normals[i], as_float(normals[i])) << "point " << i;  // normals are float
    }
    EXPECT_TRUE(std::signbit(r.points.positions[1].y()));
    EXPECT_EQ(dir.files(), std::vector<std::string>{"out.ply"});  // no temporary file left behind
  }
}

TEST(PlyWriter, Float32PrecisionWritesFloatCoordinates) {
  const PointSet p = make_points(100, Precision::Float32, 5);
  for (const bool ascii : {false, true}) {
    TempDir dir;
    io::PointTable table;
    table.positions = &p.positions;
    table.precision = Precision::Float32;
    io::write_point_ply(dir / "f.ply", table, {.ascii = ascii});
    EXPECT_TRUE(
        contains(split_ply(read_file(dir / "f.ply")).first, "property float x\nproperty float y\nproperty float z\n"));
    const ReadResult r = read_points(dir / "f.ply");
    EXPECT_EQ(r.points.precision, Precision::Float32);
    ASSERT_EQ(r.points.size(), p.size());
    for (std::size_t i = 0; i < p.size(); ++i) ASSERT_EQ(r.points.positions[i], as_float(p.positions[i])) << i;
  }
}

TEST(PlyWriter, PointTableHeaderAndBinaryBodyMatchTheHandDecodedLayout) {
  TempDir dir;
  const std::vector<Eigen::Vector3d> pos = {{1.5, -2, 4.5e6 + 0.25}, {0, 1e-3, 7}};
  const std::vector<Eigen::Vector3d> nrm = {{0, 0, 1}, {0.6, 0.8, 0}};
  io::PointTable table;
  table.positions = &pos;
  table.normals = &nrm;
  table.colours = {{255, 0, 7}, {1, 2, 3}};
  table.scalars = {{"label", io::ScalarColumn::Type::Int32, {3, -4}},
                   {"weight", io::ScalarColumn::Type::Float32, {0.5, 0.1}},
                   {"t", io::ScalarColumn::Type::Float64, {0.1, -1e300}}};
  io::write_point_ply(dir / "t.ply", table);
  const auto [header, body] = split_ply(read_file(dir / "t.ply"));
  EXPECT_EQ(header,
            "ply\nformat binary_little_endian 1.0\ncomment generated by onering\nelement vertex 2\n"
            "property double x\nproperty double y\nproperty double z\n"
            "property float nx\nproperty float ny\nproperty float nz\n"
            "property uchar red\nproperty uchar green\nproperty uchar blue\n"
            "property int label\nproperty float weight\nproperty double t\nend_header\n");
  ASSERT_EQ(body.size(), 2u * (24 + 12 + 3 + 4 + 4 + 8));
  std::size_t o = 0;
  for (std::size_t i = 0; i < 2; ++i) {
    for (int c = 0; c < 3; ++c) EXPECT_EQ(get_le<double>(body, o), pos[i][c]);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(get_le<float>(body, o), static_cast<float>(nrm[i][c]));
    for (int c = 0; c < 3; ++c) EXPECT_EQ(get_le<std::uint8_t>(body, o), table.colours[i][static_cast<std::size_t>(c)]);
    EXPECT_EQ(get_le<std::int32_t>(body, o), i == 0 ? 3 : -4);
    EXPECT_EQ(get_le<float>(body, o), i == 0 ? 0.5F : 0.1F);
    EXPECT_EQ(get_le<double>(body, o), i == 0 ? 0.1 : -1e300);
  }
}

TEST(PlyWriter, AsciiBodyIsTheShortestRoundTripText) {
  TempDir dir;
  const std::vector<Eigen::Vector3d> pos = {{1.5, -2, 0.1}, {4500000.123456789, 0, 1e-7}};
  io::PointTable table;
  table.positions = &pos;
  table.colours = {{255, 0, 7}, {1, 2, 3}};
  table.scalars = {{"w", io::ScalarColumn::Type::Float32, {0.1, 2}}, {"k", io::ScalarColumn::Type::Int32, {-3, 8}}};
  io::write_point_ply(dir / "a.ply", table, {.ascii = true});
  EXPECT_EQ(read_file(dir / "a.ply"),
            "ply\nformat ascii 1.0\ncomment generated by onering\nelement vertex 2\n"
            "property double x\nproperty double y\nproperty double z\n"
            "property uchar red\nproperty uchar green\nproperty uchar blue\n"
            "property float w\nproperty int k\nend_header\n"
            "1.5 -2 0.1 255 0 7 0.1 -3\n"
            "4500000.123456789 0 1e-07 1 2 3 2 8\n");
}

TEST(PlyWriter, AnalysisPlyHasExactlyTheDocumentedPropertiesAndValues) {
  const std::size_t n = 30;
  const PointSet p = make_points(n, Precision::Float64, 9);
  const PointAnalysis a = make_analysis(n);
  TempDir dir;
  io::write_analysis_ply(dir / "analysis.ply", p, a);
  const auto [header, body] = split_ply(read_file(dir / "analysis.ply"));
  EXPECT_EQ(header,
            "ply\nformat binary_little_endian 1.0\ncomment generated by onering\nelement vertex 30\n"
            "property double x\nproperty double y\nproperty double z\n"
            "property float nx\nproperty float ny\nproperty float nz\n"
            "property uchar red\nproperty uchar green\nproperty uchar blue\n"
            "property int shape\nproperty float feature_size\nproperty float confidence\n"
            "property float noise_score\nproperty float ring_score\nproperty int ring_size\nend_header\n");
  const std::size_t row = 24 + 12 + 3 + 4 + 4 * 4 + 4;
  ASSERT_EQ(body.size(), n * row);
  std::size_t o = 0;
  for (std::size_t i = 0; i < n; ++i) {
    SCOPED_TRACE(i);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(get_le<double>(body, o), p.positions[i][c]);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(get_le<float>(body, o), static_cast<float>(a.normals[i][c]));
    const auto colour = shape_colour(a.shape[i]);
    for (std::size_t c = 0; c < 3; ++c) EXPECT_EQ(get_le<std::uint8_t>(body, o), colour[c]);
    EXPECT_EQ(get_le<std::int32_t>(body, o), static_cast<int>(i % kShapeClassCount));
    EXPECT_EQ(get_le<float>(body, o), static_cast<float>(0.25 * static_cast<double>(i)));
    EXPECT_EQ(get_le<float>(body, o), static_cast<float>(1.0 / static_cast<double>(i + 1)));
    EXPECT_EQ(get_le<float>(body, o), static_cast<float>(0.5 + static_cast<double>(i)));
    EXPECT_EQ(get_le<float>(body, o), static_cast<float>(2.0 * static_cast<double>(i)));
    EXPECT_EQ(get_le<std::int32_t>(body, o), static_cast<int>(i % 5));
  }
  // The analysis file is also a valid input: positions and normals come back.
  const ReadResult r = read_points(dir / "analysis.ply");
  ASSERT_EQ(r.points.size(), n);
  EXPECT_EQ(r.points.positions, p.positions);
}

TEST(PlyWriter, NormalsPlyHasPositionsAndNormalsOnly) {
  PointSet p = make_points(4, Precision::Float32, 2);
  const std::vector<Eigen::Vector3d> normals(4, Eigen::Vector3d(0, 0, -1));
  TempDir dir;
  io::write_normals_ply(dir / "n.ply", p, normals, {.ascii = true});
  EXPECT_EQ(split_ply(read_file(dir / "n.ply")).first,
            "ply\nformat ascii 1.0\ncomment generated by onering\nelement vertex 4\n"
            "property float x\nproperty float y\nproperty float z\n"
            "property float nx\nproperty float ny\nproperty float nz\nend_header\n");
  const ReadResult r = read_points(dir / "n.ply");
  ASSERT_EQ(r.points.normals.size(), 4u);
  EXPECT_EQ(r.points.normals[3], Eigen::Vector3d(0, 0, -1));
}

TEST(PlyWriter, InconsistentInputThrowsBeforeTouchingTheFile) {
  TempDir dir;
  write_file(dir / "keep.ply", "old contents");
  const PointSet p = make_points(5, Precision::Float64, 1);
  const std::vector<Eigen::Vector3d> four_normals(4, Eigen::Vector3d::UnitZ());
  EXPECT_THROW(io::write_normals_ply(dir / "keep.ply", p, four_normals), ParameterError);
  io::PointTable table;
  EXPECT_THROW(io::write_point_ply(dir / "keep.ply", table), ParameterError);  // no positions
  table.positions = &p.positions;
  table.scalars = {{"x", io::ScalarColumn::Type::Float32, std::vector<double>(5, 0.0)}};
  EXPECT_THROW(io::write_point_ply(dir / "keep.ply", table), ParameterError);  // clashes with x
  table.scalars = {{"bad name", io::ScalarColumn::Type::Float32, std::vector<double>(5, 0.0)}};
  EXPECT_THROW(io::write_point_ply(dir / "keep.ply", table), ParameterError);
  table.scalars = {{"w", io::ScalarColumn::Type::Float32, std::vector<double>(3, 0.0)}};
  EXPECT_THROW(io::write_point_ply(dir / "keep.ply", table), ParameterError);
  PointAnalysis a = make_analysis(4);
  EXPECT_THROW(io::write_analysis_ply(dir / "keep.ply", p, a), ParameterError);
  EXPECT_EQ(read_file(dir / "keep.ply"), "old contents");
  EXPECT_EQ(dir.files(), std::vector<std::string>{"keep.ply"});
}

TEST(PlyWriter, FailedWritesLeaveNoFileBehind) {
  TempDir dir;
  const PointSet p = make_points(10, Precision::Float64, 4);
  io::PointTable table;
  table.positions = &p.positions;

  const fs::path no_dir = dir / "missing" / "out.ply";
  const std::string m1 = input_error([&] { io::write_point_ply(no_dir, table); });
  EXPECT_EQ(m1, no_dir.string() + ": cannot write file: folder '" + (dir / "missing").string() + "' does not exist");

  fs::create_directory(dir / "taken.ply");
  const std::string m2 = input_error([&] { io::write_point_ply(dir / "taken.ply", table); });
  EXPECT_EQ(m2, (dir / "taken.ply").string() + ": cannot write file: Is a directory");

  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) {
    ++entries;
    EXPECT_EQ(e.path().filename(), "taken.ply");
  }
  EXPECT_EQ(entries, 1u);
  EXPECT_TRUE(fs::is_empty(dir / "taken.ply"));
}

/// Lowers the file size limit for the scope, so that a large write fails part way with EFBIG.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    getrlimit(RLIMIT_FSIZE, &old_);
    rlimit lower = old_;
    lower.rlim_cur = bytes;
    ok_ = setrlimit(RLIMIT_FSIZE, &lower) == 0;
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &old_);
    std::signal(SIGXFSZ, old_handler_);
  }
  FileSizeLimit(const FileSizeLimit&) = delete;
  FileSizeLimit& operator=(const FileSizeLimit&) = delete;
  [[nodiscard]] bool ok() const { return ok_; }

 private:
  rlimit old_{};
  void (*old_handler_)(int) = nullptr;
  bool ok_ = false;
};

TEST(PlyWriter, AWriteFailingPartWayKeepsTheOldFileAndRemovesTheTemporaryOne) {
  TempDir dir;
  write_file(dir / "big.ply", "previous version");
  const PointSet p = make_points(200000, Precision::Float64, 8);  // 4.8 MB
  io::PointTable table;
  table.positions = &p.positions;
  std::string message;
  {
    FileSizeLimit limit(1 << 16);
    ASSERT_TRUE(limit.ok());
    message = input_error([&] { io::write_point_ply(dir / "big.ply", table); });
  }
  EXPECT_EQ(message, (dir / "big.ply").string() + ": cannot write file: File too large");
  EXPECT_EQ(read_file(dir / "big.ply"), "previous version");
  EXPECT_EQ(dir.files(), std::vector<std::string>{"big.ply"});
}

TEST(PlyWriter, OverwritesAnExistingFile) {
  TempDir dir;
  write_file(dir / "o.ply", "old");
  const PointSet p = make_points(3, Precision::Float64, 6);
  io::PointTable table;
  table.positions = &p.positions;
  io::write_point_ply(dir / "o.ply", table);
  EXPECT_EQ(read_points(dir / "o.ply").points.positions, p.positions);
  EXPECT_EQ(dir.files(), std::vector<std::string>{"o.ply"});
}

// ---------------------------------------------------------------------------------------------
// Text formats

TEST(TextReader, ReadsThreeColumnsWithMixedSeparatorsCommentsBlankLinesAndCrLf) {
  TempDir dir;
  write_file(dir / "p.xyz", "# exported by hand\n1 2 3\n  4,5,6\r\n7\t8 ,  9\n\n   \n# 1 2 3 4\n+10, 11 ,-1.2e1\n");
  const ReadResult r = read_points(dir / "p.xyz");
  EXPECT_EQ(r.format, "xyz");
  EXPECT_EQ(r.points.precision, Precision::Float64);
  EXPECT_FALSE(r.points.has_normals());
  EXPECT_EQ(r.points.positions, (std::vector<Eigen::Vector3d>{{1, 2, 3}, {4, 5, 6}, {7, 8, 9}, {10, 11, -12}}));
}

TEST(TextReader, SixColumnsArePositionsAndNormalsInEveryTextExtension) {
  for (const char* ext : {".xyzn", ".pwn", ".txt", ".pts", ".xyz", ".csv"}) {
    SCOPED_TRACE(ext);
    TempDir dir;
    const fs::path file = dir / (std::string("six") + ext);
    write_file(file, "1,2,3,0,0,1\n4,5,6,0.6,0.8,0\n");
    const ReadResult r = read_points(file);
    EXPECT_EQ(r.format, "xyzn");
    EXPECT_EQ(r.points.positions, (std::vector<Eigen::Vector3d>{{1, 2, 3}, {4, 5, 6}}));
    EXPECT_EQ(r.points.normals, (std::vector<Eigen::Vector3d>{{0, 0, 1}, {0.6, 0.8, 0}}));
  }
}

TEST(TextReader, ParsesNumbersExactly) {
  TempDir dir;
  write_file(dir / "e.xyz", "4500000.123456789 -0.1 1e-3\n0.30000000000000004 5e-324 -1.7976931348623157e308\n");
  const ReadResult r = read_points(dir / "e.xyz");
  ASSERT_EQ(r.points.size(), 2u);
  EXPECT_EQ(r.points.positions[0], Eigen::Vector3d(4500000.123456789, -0.1, 1e-3));
  EXPECT_EQ(r.points.positions[1], Eigen::Vector3d(0.1 + 0.2, 5e-324, -1.7976931348623157e308));
}

TEST(TextReader, AcceptsAPointCountFirstLineAndChecksIt) {
  TempDir dir;
  write_file(dir / "s.pts", "# scanner export\n3\n1 2 3\n4 5 6\n7 8 9\n");
  EXPECT_EQ(read_points(dir / "s.pts").points.size(), 3u);
  write_file(dir / "bad.pts", "4\n1 2 3\n4 5 6\n7 8 9\n");
  EXPECT_EQ(read_error(dir / "bad.pts"),
            (dir / "bad.pts").string() + ": line 1: the point count line says 4 points but the file has 3");
  write_file(dir / "one.xyz", "1 2 3\n5\n");  // a single number later on is a short data line
  EXPECT_EQ(read_error(dir / "one.xyz"),
            (dir / "one.xyz").string() + ": line 2: expected 3 columns like line 1, found 1");
}

TEST(TextReader, CsvColumnNameLineMustNameXyzOrXyzNormals) {
  TempDir dir;
  write_file(dir / "h.csv", "x,y,z\n1,2,3\n");
  EXPECT_EQ(read_points(dir / "h.csv").points.positions, (std::vector<Eigen::Vector3d>{{1, 2, 3}}));
  write_file(dir / "hn.csv", "\"X\",\"Y\",\"Z\",\"nx\",\"ny\",\"nz\"\n1,2,3,0,0,1\n");
  EXPECT_EQ(read_points(dir / "hn.csv").points.normals, (std::vector<Eigen::Vector3d>{{0, 0, 1}}));
  write_file(dir / "swap.csv", "nx,ny,nz,x,y,z\n0,0,1,1,2,3\n");
  EXPECT_TRUE(contains(read_error(dir / "swap.csv"),
                       (dir / "swap.csv").string() + ": line 1: column names 'nx,ny,nz,x,y,z' are not x,y,z"));
  write_file(dir / "h.txt", "x y z\n1 2 3\n");  // only .csv has a header line
  EXPECT_EQ(read_error(dir / "h.txt"), (dir / "h.txt").string() + ": line 1: non-numeric token 'x'");
  write_file(dir / "short.csv", "x,y,z\n1,2,3,4\n");
  EXPECT_EQ(read_error(dir / "short.csv"),
            (dir / "short.csv").string() + ": line 2: expected 3 columns like line 1, found 4");
}

TEST(TextReader, RejectsBadTokensNamingTheLineAndToken) {
  std::string good;
  for (int i = 0; i < 16; ++i) good += "1 2 3\n";
  for (const char* bad : {"abc", "1.0abc", "nan?", "1,5", "0x10", "--1", "1e", "."}) {
    SCOPED_TRACE(bad);
    TempDir dir;
    write_file(dir / "pts.xyz", good + "1 " + bad + " 3\n");
    const std::string m = read_error(dir / "pts.xyz");
    if (std::string(bad) == "1,5")
      EXPECT_EQ(m, (dir / "pts.xyz").string() + ": line 17: expected 3 columns like line 1, found 4");
    else
      EXPECT_EQ(m, (dir / "pts.xyz").string() + ": line 17: non-numeric token '" + bad + "'");
  }
  TempDir dir;
  write_file(dir / "big.xyz", "1 2 1e999\n");
  EXPECT_EQ(read_error(dir / "big.xyz"), (dir / "big.xyz").string() + ": line 1: number '1e999' is out of range");
}

TEST(TextReader, RejectsColumnCountChangesAndUnsupportedCounts) {
  TempDir dir;
  write_file(dir / "a.xyz", "1 2 3\n# note\n1 2 3 4\n");
  EXPECT_EQ(read_error(dir / "a.xyz"), (dir / "a.xyz").string() + ": line 3: expected 3 columns like line 1, found 4");
  write_file(dir / "b.xyz", "1 2 3 4\n");
  EXPECT_EQ(read_error(dir / "b.xyz"),
            (dir / "b.xyz").string() + ": line 1: found 4 columns; expected 3 (x y z) or 6 (x y z nx ny nz)");
  write_file(dir / "c.csv", "1,,2,3\n");
  EXPECT_EQ(read_error(dir / "c.csv"),
            (dir / "c.csv").string() + ": line 1: empty field (two separators with no value between them)");
  write_file(dir / "d.csv", "1,2,3,\n");
  EXPECT_TRUE(contains(read_error(dir / "d.csv"), (dir / "d.csv").string() + ": line 1: empty field"));
}

TEST(TextReader, EmptyAndCommentOnlyFilesHaveNoPoints) {
  TempDir dir;
  write_file(dir / "empty.xyz", "");
  EXPECT_EQ(read_error(dir / "empty.xyz"), (dir / "empty.xyz").string() + ": file is empty");
  write_file(dir / "c.xyz", "# nothing\n\n   \n");
  EXPECT_EQ(read_error(dir / "c.xyz"), (dir / "c.xyz").string() + ": no points");
  write_file(dir / "z.pts", "0\n");
  EXPECT_EQ(read_error(dir / "z.pts"), (dir / "z.pts").string() + ": no points");
}

TEST(TextReader, NanAndInfiniteValuesAreRejectedOrDropped) {
  TempDir dir;
  write_file(dir / "c.xyz", "1 1 1\n2 2 2\n3 3 3\n4 4 4\nnan 5 5\n6 -inf 6\n7 7 infinity\n8 8 8\n");
  EXPECT_EQ(
      read_error(dir / "c.xyz"),
      (dir / "c.xyz").string() + ": line 5: coordinate is NaN or infinite (use --drop-invalid to drop such points)");
  const ReadResult r = read_points(dir / "c.xyz", {.drop_invalid = true});
  EXPECT_EQ(r.dropped_invalid, 3u);
  EXPECT_EQ(r.points.positions, (std::vector<Eigen::Vector3d>{{1, 1, 1}, {2, 2, 2}, {3, 3, 3}, {4, 4, 4}, {8, 8, 8}}));

  write_file(dir / "n.xyzn", "1 1 1 0 0 1\n2 2 2 nan 0 1\n3 3 3 1 0 0\n");
  EXPECT_EQ(read_error(dir / "n.xyzn"),
            (dir / "n.xyzn").string() + ": line 2: normal is NaN or infinite (use --drop-invalid to drop such points)");
  const ReadResult rn = read_points(dir / "n.xyzn", {.drop_invalid = true});
  EXPECT_EQ(rn.dropped_invalid, 1u);
  EXPECT_EQ(rn.points.positions, (std::vector<Eigen::Vector3d>{{1, 1, 1}, {3, 3, 3}}));
  EXPECT_EQ(rn.points.normals, (std::vector<Eigen::Vector3d>{{0, 0, 1}, {1, 0, 0}}));

  write_file(dir / "all.xyz", "nan 1 1\n1 inf 1\n");
  EXPECT_EQ(read_error(dir / "all.xyz", {.drop_invalid = true}),
            (dir / "all.xyz").string() + ": no points (all 2 had NaN or infinite values and were dropped)");
}

// ---------------------------------------------------------------------------------------------
// OFF and OBJ vertices

TEST(MeshVertexIo, ReadsOffVerticesIgnoringFacesAndComments) {
  TempDir dir;
  write_file(dir / "m.off",
             "OFF\n# a tetrahedron\n4 4 6\n0 0 0\n1 0 0 # comment after a vertex\n\n0 1 0\n0 0 1.5\n"
             "3 0 1 2\n3 0 1 3\n3 0 2 3\n3 1 2 3\n");
  const ReadResult r = read_points(dir / "m.off");
  EXPECT_EQ(r.format, "off");
  EXPECT_EQ(r.points.positions, (std::vector<Eigen::Vector3d>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1.5}}));
  EXPECT_FALSE(r.points.has_normals());

  write_file(dir / "inline.off",
             "OFF 2 0 0\n1 2 3\n4 5 6 255 0 0 255\n");  // counts on the OFF line, a COFF-style colour
  EXPECT_EQ(read_points(dir / "inline.off").points.positions, (std::vector<Eigen::Vector3d>{{1, 2, 3}, {4, 5, 6}}));

  write_file(dir / "n.off", "NOFF\n2 0 0\n1 2 3 0 0 1\n4 5 6 1 0 0\n");
  const ReadResult rn = read_points(dir / "n.off");
  EXPECT_EQ(rn.points.normals, (std::vector<Eigen::Vector3d>{{0, 0, 1}, {1, 0, 0}}));
}

TEST(MeshVertexIo, RejectsTruncatedOrMalformedOffFiles) {
  TempDir dir;
  write_file(dir / "t.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n");
  EXPECT_EQ(read_error(dir / "t.off"),
            (dir / "t.off").string() + ": line 2: the header declares 4 vertices but the file ends after 3");
  write_file(dir / "h.off", "PLY\n1 0 0\n0 0 0\n");
  EXPECT_EQ(read_error(dir / "h.off"),
            (dir / "h.off").string() + ": line 1: not an OFF file (the first line is 'PLY', expected 'OFF')");
  write_file(dir / "c.off", "OFF\nfour 0 0\n");
  EXPECT_EQ(read_error(dir / "c.off"),
            (dir / "c.off").string() + ": line 2: expected the counts 'VERTICES FACES EDGES', found 'four 0 0'");
  write_file(dir / "v.off", "OFF\n2 0 0\n0 0 0\n1 2\n");
  EXPECT_EQ(read_error(dir / "v.off"),
            (dir / "v.off").string() + ": line 4: vertex 1: expected 3 coordinates, found 2");
  write_file(dir / "x.off", "OFF\n1 0 0\n0 zero 0\n");
  EXPECT_EQ(read_error(dir / "x.off"), (dir / "x.off").string() + ": line 3: non-numeric token 'zero'");
  write_file(dir / "4.off", "4OFF\n1 0 0\n0 0 0 1\n");
  EXPECT_TRUE(contains(read_error(dir / "4.off"), ": line 1: unsupported OFF variant '4OFF'"));
  write_file(dir / "nan.off", "OFF\n2 0 0\n0 0 0\nnan 0 0\n");
  EXPECT_EQ(
      read_error(dir / "nan.off"),
      (dir / "nan.off").string() + ": line 4: coordinate is NaN or infinite (use --drop-invalid to drop such points)");
  EXPECT_EQ(read_points(dir / "nan.off", {.drop_invalid = true}).dropped_invalid, 1u);
}

TEST(MeshVertexIo, ReadsObjVertexLinesOnly) {
  TempDir dir;
  write_file(dir / "m.obj",
             "# cube corner\nmtllib m.mtl\no thing\nv 0 0 0\nvn 0 0 1\nvt 0.5 0.5\nv 1.5 0 0 1.0\n"
             "\tv 0 2 0 0.1 0.2 0.3\ng side\nusemtl red\nf 1 2 3\nf 1//1 2//1 3//1\nvp 0.1\nv -1 -2 -3\n");
  const ReadResult r = read_points(dir / "m.obj");
  EXPECT_EQ(r.format, "obj");
  EXPECT_FALSE(r.points.has_normals());
  EXPECT_EQ(r.points.positions, (std::vector<Eigen::Vector3d>{{0, 0, 0}, {1.5, 0, 0}, {0, 2, 0}, {-1, -2, -3}}));

  write_file(dir / "short.obj", "v 1 2 3\nv 1 2\n");
  EXPECT_EQ(read_error(dir / "short.obj"),
            (dir / "short.obj").string() + ": line 2: expected 'v x y z', found 2 coordinates");
  write_file(dir / "tok.obj", "v 1 2 3x\n");
  EXPECT_EQ(read_error(dir / "tok.obj"), (dir / "tok.obj").string() + ": line 1: non-numeric token '3x'");
  write_file(dir / "none.obj", "vn 0 0 1\nf 1 2 3\n");
  EXPECT_EQ(read_error(dir / "none.obj"), (dir / "none.obj").string() + ": no points");
}

// ---------------------------------------------------------------------------------------------
// The one-rings file

TEST(RingsFile, RoundTripsRingsPositionsAndNormalsInBinaryAndAscii) {
  std::mt19937_64 rng(23);
  const std::size_t n = 300;
  for (const Precision precision : {Precision::Float64, Precision::Float32}) {
    PointSet p = make_points(n, precision, 31);
    PointAnalysis a;
    a.resize(n);
    a.normals = test::sphere_points(n, 1.0, 12);
    a.rings.offsets.assign(1, 0);
    std::uniform_int_distribution<std::uint32_t> index(0, static_cast<std::uint32_t>(n - 1));
    std::uniform_int_distribution<int> size(0, 12);
    for (std::size_t i = 0; i < n; ++i) {
      const int k = i == 7 ? 255 : size(rng);  // one ring of the largest size a uchar count allows
      for (int j = 0; j < k; ++j) a.rings.indices.push_back(index(rng));
      a.rings.offsets.push_back(static_cast<std::uint32_t>(a.rings.indices.size()));
    }
    for (const bool ascii : {false, true}) {
      SCOPED_TRACE(testing::Message() << (ascii ? "ascii " : "binary ")
                                      << (precision == Precision::Float32 ? "float" : "double"));
      TempDir dir;
      io::write_rings_ply(dir / "rings.ply", p, a, {.ascii = ascii});
      const io::RingsFile r = io::read_rings_ply(dir / "rings.ply");
      EXPECT_EQ(r.points.precision, precision);
      ASSERT_EQ(r.points.size(), n);
      ASSERT_EQ(r.points.normals.size(), n);
      for (std::size_t i = 0; i < n; ++i) {
        ASSERT_EQ(r.points.positions[i], precision == Precision::Float32 ? as_float(p.positions[i]) : p.positions[i]);
        ASSERT_EQ(r.points.normals[i], as_float(a.normals[i]));
      }
      EXPECT_EQ(r.rings.offsets, a.rings.offsets);
      EXPECT_EQ(r.rings.indices, a.rings.indices);
      // The rings file is also a valid point input (the onering element is skipped).
      EXPECT_EQ(read_points(dir / "rings.ply").points.size(), n);
    }
  }
}

TEST(RingsFile, HeaderFollowsTheSpec) {
  const PointSet p = make_points(3, Precision::Float64, 2);
  const PointAnalysis a = make_analysis(3);
  TempDir dir;
  io::write_rings_ply(dir / "r.ply", p, a);
  const auto [header, body] = split_ply(read_file(dir / "r.ply"));
  EXPECT_EQ(header,
            "ply\nformat binary_little_endian 1.0\ncomment generated by onering\nelement vertex 3\n"
            "property double x\nproperty double y\nproperty double z\n"
            "property float nx\nproperty float ny\nproperty float nz\n"
            "element onering 3\nproperty list uchar int vertex_indices\nend_header\n");
  // Rings {}, {2}, {0, 1} after 3 vertices of 36 bytes: counts 0, 1, 2 then int indices.
  std::size_t o = 3 * 36;
  ASSERT_EQ(body.size(), o + 3 + 3 * 4);
  EXPECT_EQ(get_le<std::uint8_t>(body, o), 0);
  EXPECT_EQ(get_le<std::uint8_t>(body, o), 1);
  EXPECT_EQ(get_le<std::int32_t>(body, o), 2);
  EXPECT_EQ(get_le<std::uint8_t>(body, o), 2);
  EXPECT_EQ(get_le<std::int32_t>(body, o), 0);
  EXPECT_EQ(get_le<std::int32_t>(body, o), 1);
}

TEST(RingsFile, ReadsAHandWrittenAsciiRingsFile) {
  TempDir dir;
  write_file(dir / "r.ply",
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
             "property float nx\nproperty float ny\nproperty float nz\n"
             "element onering 3\nproperty list uchar int vertex_indices\nend_header\n"
             "0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n2 1 2\n0\n2 0 1\n");
  const io::RingsFile r = io::read_rings_ply(dir / "r.ply");
  EXPECT_EQ(r.points.positions, (std::vector<Eigen::Vector3d>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
  EXPECT_EQ(r.rings.offsets, (std::vector<std::uint32_t>{0, 2, 2, 4}));
  EXPECT_EQ(r.rings.indices, (std::vector<std::uint32_t>{1, 2, 0, 1}));
}

TEST(RingsFile, RejectsOutOfRangeIndicesAndMismatchedCounts) {
  TempDir dir;
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n";
  const std::string verts = "0 0 0\n1 0 0\n0 1 0\n";
  write_file(dir / "range.ply", head + "element onering 3\nproperty list uchar int vertex_indices\nend_header\n" +
                                    verts + "2 1 2\n1 3\n0\n");
  EXPECT_EQ(input_error([&] { (void)io::read_rings_ply(dir / "range.ply"); }),
            (dir / "range.ply").string() + ": onering 1 (line 14): vertex index 3 out of range (3 vertices)");
  write_file(dir / "neg.ply",
             head + "element onering 3\nproperty list uchar int vertex_indices\nend_header\n" + verts + "0\n0\n1 -1\n");
  EXPECT_TRUE(contains(input_error([&] { (void)io::read_rings_ply(dir / "neg.ply"); }),
                       ": onering 2 (line 15): vertex index -1 out of range"));
  write_file(dir / "count.ply",
             head + "element onering 2\nproperty list uchar int vertex_indices\nend_header\n" + verts + "0\n0\n");
  EXPECT_EQ(input_error([&] { (void)io::read_rings_ply(dir / "count.ply"); }),
            (dir / "count.ply").string() + ": header: element onering count 2 but element vertex count 3");
  write_file(dir / "none.ply", head + "end_header\n" + verts);
  EXPECT_EQ(input_error([&] { (void)io::read_rings_ply(dir / "none.ply"); }),
            (dir / "none.ply").string() + ": header: no 'onering' element (not a one-rings file)");
}

TEST(RingsFile, WriterRejectsRingsLongerThanAUcharCount) {
  const PointSet p = make_points(300, Precision::Float64, 2);
  PointAnalysis a;
  a.resize(300);
  a.rings.offsets.assign(301, 256);
  a.rings.offsets[0] = 0;
  for (std::uint32_t j = 0; j < 256; ++j) a.rings.indices.push_back(j);
  TempDir dir;
  EXPECT_THROW(io::write_rings_ply(dir / "r.ply", p, a), ParameterError);
  EXPECT_TRUE(dir.files().empty());
}

// ---------------------------------------------------------------------------------------------
// Dispatch and file errors

TEST(PointIo, RejectsUnknownAndMissingExtensions) {
  TempDir dir;
  write_file(dir / "x.foo", "1 2 3\n");
  EXPECT_EQ(read_error(dir / "x.foo"),
            (dir / "x.foo").string() +
                ": unknown extension '.foo' (supported: .ply .xyz .xyzn .pts .pwn .txt .csv .off .obj)");
  write_file(dir / "noext", "1 2 3\n");
  EXPECT_TRUE(contains(read_error(dir / "noext"), (dir / "noext").string() + ": no file extension (supported: .ply"));
}

TEST(PointIo, ReportsMissingFilesAndDirectories) {
  TempDir dir;
  EXPECT_EQ(read_error(dir / "missing.ply"),
            (dir / "missing.ply").string() + ": cannot open file: No such file or directory");
  fs::create_directory(dir / "folder.xyz");
  EXPECT_EQ(read_error(dir / "folder.xyz"), (dir / "folder.xyz").string() + ": cannot open file: Is a directory");
  write_file(dir / "empty.ply", "");
  EXPECT_EQ(read_error(dir / "empty.ply"), (dir / "empty.ply").string() + ": file is empty");
}

TEST(PointIo, ExtensionsAreCaseInsensitive) {
  TempDir dir;
  write_file(dir / "a.XYZ", "1 2 3\n");
  EXPECT_EQ(read_points(dir / "a.XYZ").points.size(), 1u);
  write_file(dir / "b.Ply",
             "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
             "property float z\nend_header\n1 2 3\n");
  EXPECT_EQ(read_points(dir / "b.Ply").format, "ply-ascii");
  write_file(dir / "c.OBJ", "v 1 2 3\n");
  EXPECT_EQ(read_points(dir / "c.OBJ").format, "obj");
}

TEST(PointIo, KeepsPointOrderThroughEveryFormat) {
  const PointSet p = make_points(500, Precision::Float64, 77);
  std::string xyz;
  std::string off = "OFF\n500 0 0\n";
  std::string obj;
  char buf[128];
  for (const auto& q : p.positions) {
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", q.x(), q.y(), q.z());
    xyz += buf;
    off += buf;
    obj += std::string("v ") + buf;
  }
  TempDir dir;
  write_file(dir / "p.xyz", xyz);
  write_file(dir / "p.off", off);
  write_file(dir / "p.obj", obj);
  EXPECT_EQ(read_points(dir / "p.xyz").points.positions, p.positions);
  EXPECT_EQ(read_points(dir / "p.off").points.positions, p.positions);
  EXPECT_EQ(read_points(dir / "p.obj").points.positions, p.positions);
}

#ifdef ONERING_OPEN3D_PYTHON
// Open3D (the Python module Debian ships) reads what we write (point count, positions, normals,
// colours), and we read what Open3D writes back.
TEST(Open3dPlyInterop, ReadsOurBinaryAndAsciiPlyWithNormalsAndColours) {
  TempDir dir;
  // For each input file IN, writes IN.txt: "count has_normals has_colours", then x y z nx ny nz r g b per point.
  write_file(
      dir / "read.py",
      "import sys\nimport numpy as np\nimport open3d as o3d\n"
      "for name in sys.argv[1:]:\n"
      "    pc = o3d.io.read_point_cloud(name)\n"
      "    p, n, c = np.asarray(pc.points), np.asarray(pc.normals), np.asarray(pc.colors)\n"
      "    with open(name + '.txt', 'w') as f:\n"
      "        f.write(f'{len(p)} {int(pc.has_normals())} {int(pc.has_colors())}\\n')\n"
      "        for i in range(len(p)):\n"
      "            row = list(p[i]) + (list(n[i]) if len(n) else [0] * 3) + (list(c[i]) if len(c) else [0] * 3)\n"
      "            f.write(' '.join(repr(float(v)) for v in row) + '\\n')\n"
      "    o3d.io.write_point_cloud(name + '.o3d-bin.ply', pc, write_ascii=False)\n"
      "    o3d.io.write_point_cloud(name + '.o3d-ascii.ply', pc, write_ascii=True)\n");
  const std::size_t n = 257;
  const PointSet p = make_points(n, Precision::Float64, 5);
  const PointAnalysis a = make_analysis(n);
  struct Case {
    std::string file;
    bool ascii;
    bool analysis;
  };
  const std::vector<Case> cases = {{"normals-bin.ply", false, false},
                                   {"normals-ascii.ply", true, false},
                                   {"analysis-bin.ply", false, true},
                                   {"analysis-ascii.ply", true, true}};
  std::string command = std::string(ONERING_OPEN3D_PYTHON) + " '" + (dir / "read.py").string() + "'";
  for (const Case& c : cases) {
    if (c.analysis)
      io::write_analysis_ply(dir / c.file, p, a, {.ascii = c.ascii});
    else
      io::write_normals_ply(dir / c.file, p, a.normals, {.ascii = c.ascii});
    command += " '" + (dir / c.file).string() + "'";
  }
  command += " > /dev/null 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    std::istringstream in(read_file(dir / (c.file + ".txt")));
    std::size_t count = 0;
    int has_normals = 0;
    int has_colours = 0;
    in >> count >> has_normals >> has_colours;
    ASSERT_EQ(count, n);
    EXPECT_EQ(has_normals, 1);
    EXPECT_EQ(has_colours, c.analysis ? 1 : 0);
    for (std::size_t i = 0; i < n; ++i) {
      double v[9];
      for (double& x : v) in >> x;
      ASSERT_TRUE(in) << "row " << i;
      EXPECT_EQ(Eigen::Vector3d(v[0], v[1], v[2]), p.positions[i]) << "row " << i;
      // Normals are floats; Open3D parses ASCII floats as doubles, so compare to float precision.
      EXPECT_LT((Eigen::Vector3d(v[3], v[4], v[5]) - a.normals[i]).norm(), 1e-7) << "row " << i;
      if (c.analysis) {
        const auto colour = shape_colour(a.shape[i]);
        for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(v[6 + k], colour[k] / 255.0, 1e-12) << "row " << i;
      }
    }
    // Open3D writes double x y z and nx ny nz; its ASCII writer keeps only 6 significant digits.
    for (const bool o3d_ascii : {false, true}) {
      SCOPED_TRACE(o3d_ascii ? "written back by Open3D as ascii" : "written back by Open3D as binary");
      const ReadResult r = read_points(dir / (c.file + (o3d_ascii ? ".o3d-ascii.ply" : ".o3d-bin.ply")));
      EXPECT_EQ(r.format, o3d_ascii ? "ply-ascii" : "ply-binary-le");
      ASSERT_EQ(r.points.size(), n);
      ASSERT_TRUE(r.points.has_normals());
      for (std::size_t i = 0; i < n; ++i) {
        if (o3d_ascii) {
          for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(r.points.positions[i][k], p.positions[i][k], 5e-6 * std::abs(p.positions[i][k])) << "row " << i;
            EXPECT_NEAR(r.points.normals[i][k], a.normals[i][k], 5e-6) << "row " << i;
          }
        } else {
          EXPECT_EQ(r.points.positions[i], p.positions[i]) << "row " << i;
          if (c.ascii)  // Open3D read our shortest float text as double
            EXPECT_LT((r.points.normals[i] - a.normals[i]).norm(), 1e-7) << "row " << i;
          else
            EXPECT_EQ(r.points.normals[i], as_float(a.normals[i])) << "row " << i;
        }
      }
    }
  }
}
#endif

}  // namespace
}  // namespace onering
