// Point I/O entry points: format dispatch by extension, the temp-file + rename writer, and the
// point and normals PLY writers. Formats and error behaviour: docs/file-formats.md.

#include "onering/core/io/point_io.hpp"

#include "io/io_common.hpp"
#include "io/ply.hpp"
#include "io/text_formats.hpp"
#include "onering/core/error.hpp"

#include <sys/mman.h>
#include <unistd.h>
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <string_view>
#include <utility>

namespace onering::io {

// ---------------------------------------------------------------------------------------------
// The before-write hook

namespace {
std::atomic<BeforeWriteHook> before_write_hook{nullptr};
}  // namespace

void set_before_write_hook(BeforeWriteHook hook) { before_write_hook.store(hook); }

void before_write() {
  if (const BeforeWriteHook hook = before_write_hook.load()) hook();
}

// ---------------------------------------------------------------------------------------------
// Shared helpers (io_common.hpp)

namespace detail {

void fail(const std::string& file, const std::string& what) { throw InputError(file + ": " + what); }

std::string quote_token(std::string_view token) {
  constexpr std::size_t kMax = 40;
  std::string s;
  s.reserve(std::min(token.size(), kMax) + 3);
  for (std::size_t i = 0; i < token.size() && i < kMax; ++i) {
    const auto c = static_cast<unsigned char>(token[i]);
    s += (c < 0x20 || c == 0x7f) ? '?' : static_cast<char>(c);
  }
  if (token.size() > kMax) s += "...";
  return s;
}

std::string bad_number(std::string_view token, NumberStatus status) {
  if (status == NumberStatus::OutOfRange) return "number '" + quote_token(token) + "' is out of range";
  return "non-numeric token '" + quote_token(token) + "'";
}

namespace {
std::string errno_message(int e) { return std::error_code(e, std::generic_category()).message(); }
}  // namespace

namespace {
constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kMapThreshold = std::size_t{4} << 20;  // below this, new[] is cheaper
}  // namespace

ByteBuffer::ByteBuffer(std::size_t capacity) : capacity_(capacity) {
  if (capacity >= kMapThreshold) {
    const std::size_t length = (capacity + kHugePage - 1) / kHugePage * kHugePage;
    void* p = ::mmap(nullptr, length, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (p != MAP_FAILED) {
      ::madvise(p, length, MADV_HUGEPAGE);  // a hint; failure is harmless
      data_ = static_cast<char*>(p);
      mapped_ = length;
      return;
    }
  }
  data_ = new char[capacity];
}

ByteBuffer::~ByteBuffer() {
  if (mapped_ != 0)
    ::munmap(data_, mapped_);
  else
    delete[] data_;
}

ByteBuffer::ByteBuffer(ByteBuffer&& other) noexcept
    : data_(std::exchange(other.data_, nullptr)),
      capacity_(std::exchange(other.capacity_, 0)),
      mapped_(std::exchange(other.mapped_, 0)) {}

ByteBuffer& ByteBuffer::operator=(ByteBuffer&& other) noexcept {
  if (this != &other) {
    ByteBuffer old(std::move(*this));
    data_ = std::exchange(other.data_, nullptr);
    capacity_ = std::exchange(other.capacity_, 0);
    mapped_ = std::exchange(other.mapped_, 0);
  }
  return *this;
}

void advise_huge_pages(const void* p, std::size_t bytes) {
  if (bytes < kMapThreshold) return;
  const std::size_t page = 4096;
  const auto begin = (reinterpret_cast<std::uintptr_t>(p) + page - 1) / page * page;
  const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) / page * page;
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

void reserve_points(PointSet& points, std::size_t n, bool with_normals) {
  points.positions.reserve(n);
  advise_huge_pages(points.positions.data(), n * sizeof(Eigen::Vector3d));
  if (!with_normals) return;
  points.normals.reserve(n);
  advise_huge_pages(points.normals.data(), n * sizeof(Eigen::Vector3d));
}

FileData load_file(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) fail(name, "cannot open file: " + errno_message(EISDIR));
  std::FILE* f = std::fopen(file.c_str(), "rb");
  if (f == nullptr) fail(name, "cannot open file: " + errno_message(errno));
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> closer(f, &std::fclose);
  std::setvbuf(f, nullptr, _IONBF, 0);  // we read straight into our buffer

  // One read of the size the file system reports; keep reading (doubling) should the file be longer.
  const auto hint = std::filesystem::file_size(file, ec);
  FileData data;
  data.bytes = ByteBuffer(ec ? std::size_t{1} << 16 : static_cast<std::size_t>(hint) + 1);
  for (;;) {
    const std::size_t capacity = data.bytes.capacity();
    data.size += std::fread(data.bytes.data() + data.size, 1, capacity - data.size, f);
    if (std::ferror(f) != 0) fail(name, "cannot read file: " + errno_message(errno));
    if (data.size < capacity) break;  // short read without error: end of file
    ByteBuffer bigger(2 * capacity);
    std::memcpy(bigger.data(), data.bytes.data(), data.size);
    data.bytes = std::move(bigger);
  }
  if (data.size == 0) fail(name, "file is empty");
  return data;
}

void require_points(const std::string& file, const PointSet& points, std::size_t dropped_invalid) {
  if (!points.positions.empty()) return;
  if (dropped_invalid != 0)
    fail(file, "no points (all " + std::to_string(dropped_invalid) + " had NaN or infinite values and were dropped)");
  fail(file, "no points");
}

OutputBuffer::OutputBuffer(std::FILE* file, const std::string& name)
    : file_(file), name_(name), buffer_(std::size_t{1} << 20) {}

void OutputBuffer::grow_or_flush(std::size_t n) {
  flush();
  if (buffer_.capacity() < n) buffer_ = ByteBuffer(n);
}

void OutputBuffer::write(std::string_view text) {
  std::memcpy(room(text.size()), text.data(), text.size());
  advance(text.size());
}

void OutputBuffer::flush() {
  if (used_ == 0) return;
  if (std::fwrite(buffer_.data(), 1, used_, file_) != used_) fail(name_, "cannot write file: " + errno_message(errno));
  used_ = 0;
}

void write_atomically(const std::filesystem::path& file, const std::function<void(OutputBuffer&)>& write) {
  namespace fs = std::filesystem;
  before_write();
  const std::string name = file.string();
  std::error_code ec;
  if (!file.has_filename() || fs::is_directory(file, ec)) fail(name, "cannot write file: " + errno_message(EISDIR));
  const fs::path dir = file.parent_path();
  static std::atomic<unsigned> sequence{0};
  std::string tmp_name = ".";  // built with += : GCC 12 warns falsely (-Wrestrict) on "." + std::string
  tmp_name += file.filename().string();
  tmp_name += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(sequence++);
  const fs::path tmp = dir / tmp_name;
  std::FILE* f = std::fopen(tmp.c_str(), "wbx");  // x: never clobber an existing file
  if (f == nullptr) {
    const int e = errno;
    if (e == ENOENT && !dir.empty() && !fs::is_directory(dir, ec))
      fail(name, "cannot write file: folder '" + dir.string() + "' does not exist");
    fail(name, "cannot write file: " + errno_message(e));
  }
  std::setvbuf(f, nullptr, _IONBF, 0);  // OutputBuffer already writes in large chunks

  // Until the rename succeeds, every exit removes the temporary file.
  struct Cleanup {
    std::FILE*& f;
    const fs::path& tmp;
    bool committed = false;
    Cleanup(std::FILE*& file_ref, const fs::path& path) : f(file_ref), tmp(path) {}
    Cleanup(const Cleanup&) = delete;
    Cleanup& operator=(const Cleanup&) = delete;
    ~Cleanup() {
      if (committed) return;
      if (f != nullptr) std::fclose(f);
      std::error_code ignored;
      fs::remove(tmp, ignored);
    }
  } cleanup(f, tmp);

  OutputBuffer out(f, name);
  write(out);
  out.flush();
  std::FILE* closing = f;
  f = nullptr;
  if (std::fclose(closing) != 0) fail(name, "cannot write file: " + errno_message(errno));
  fs::rename(tmp, file, ec);
  if (ec) fail(name, "cannot write file: " + ec.message());
  cleanup.committed = true;
}

}  // namespace detail

// ---------------------------------------------------------------------------------------------
// Reading

namespace {

constexpr std::string_view kSupported = ".ply .xyz .xyzn .pts .pwn .txt .csv .off .obj";

std::string lower(std::string s) {
  for (char& c : s)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return s;
}

}  // namespace

ReadResult read_points(const std::filesystem::path& file, const ReadOptions& options) {
  const std::string name = file.string();
  const std::string ext = lower(file.extension().string());
  enum class Kind : std::uint8_t { Ply, Text, Csv, Off, Obj };
  Kind kind = Kind::Text;
  if (ext == ".ply")
    kind = Kind::Ply;
  else if (ext == ".xyz" || ext == ".xyzn" || ext == ".pts" || ext == ".pwn" || ext == ".txt")
    kind = Kind::Text;
  else if (ext == ".csv")
    kind = Kind::Csv;
  else if (ext == ".off")
    kind = Kind::Off;
  else if (ext == ".obj")
    kind = Kind::Obj;
  else if (ext.empty())
    detail::fail(name, "no file extension (supported: " + std::string(kSupported) + ")");
  else
    detail::fail(name,
                 "unknown extension '" + detail::quote_token(ext) + "' (supported: " + std::string(kSupported) + ")");

  const detail::FileData data = detail::load_file(file);
  switch (kind) {
    case Kind::Ply:
      return detail::read_ply_points(name, data.view(), options);
    case Kind::Text:
      return detail::read_text_points(name, data.view(), false, options);
    case Kind::Csv:
      return detail::read_text_points(name, data.view(), true, options);
    case Kind::Off:
      return detail::read_off_vertices(name, data.view(), options);
    case Kind::Obj:
      return detail::read_obj_vertices(name, data.view(), options);
  }
  return {};
}

// ---------------------------------------------------------------------------------------------
// Writing

void writer_argument_error(const std::string& file, const std::string& what) {
  throw ParameterError(file + ": " + what);
}

void require_rows(const std::string& file, const std::string& what, std::size_t got, std::size_t n) {
  if (got != n)
    writer_argument_error(
        file, what + " has " + std::to_string(got) + " entries, expected " + std::to_string(n) + " (one per point)");
}

void write_point_ply(const std::filesystem::path& file, const PointTable& table, const WriteOptions& options) {
  const std::string name = file.string();
  if (table.positions == nullptr) writer_argument_error(name, "PointTable::positions is null");
  const std::size_t n = table.positions->size();
  PlyElementOut vertex{"vertex", n, {}, {}};
  add_position_columns(vertex, *table.positions, table.precision);
  if (table.normals != nullptr) {
    require_rows(name, "normals", table.normals->size(), n);
    add_normal_columns(vertex, *table.normals);
  }
  if (!table.colours.empty()) {
    require_rows(name, "colours", table.colours.size(), n);
    add_colour_columns(vertex, table.colours);
  }
  for (const ScalarColumn& s : table.scalars) {
    const bool printable =
        !s.name.empty() && std::all_of(s.name.begin(), s.name.end(), [](char c) { return c > ' ' && c < 0x7f; });
    if (!printable)
      writer_argument_error(name, "scalar column name '" + detail::quote_token(s.name) +
                             "' is not a PLY property name (empty, blank or non-ASCII)");
    const bool taken =
        std::any_of(vertex.columns.begin(), vertex.columns.end(), [&](const PlyColumn& c) { return c.name == s.name; });
    if (taken) writer_argument_error(name, "scalar column name '" + s.name + "' is used twice");
    require_rows(name, "scalar column '" + s.name + "'", s.values.size(), n);
    const PlyType t = s.type == ScalarColumn::Type::Int32     ? PlyType::Int32
                      : s.type == ScalarColumn::Type::Float32 ? PlyType::Float32
                                                              : PlyType::Float64;
    vertex.columns.push_back(PlyColumn::of_doubles(s.name, t, s.values));
  }
  write_ply(file, {vertex}, options);
}

void write_normals_ply(const std::filesystem::path& file, const PointSet& points,
                       const std::vector<Eigen::Vector3d>& normals, const WriteOptions& options) {
  require_rows(file.string(), "normals", normals.size(), points.size());
  PlyElementOut vertex{"vertex", points.size(), {}, {}};
  add_position_columns(vertex, points.positions, points.precision);
  add_normal_columns(vertex, normals);
  write_ply(file, {vertex}, options);
}

}  // namespace onering::io
