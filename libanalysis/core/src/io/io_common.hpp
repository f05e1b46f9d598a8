#pragma once
// Private helpers shared by the point readers and writers (not installed): whole-file loading,
// strict number parsing, the NaN/Inf policy, buffered output and the temp-file + rename writer.

#include "onering/core/error.hpp"
#include "onering/core/point_set.hpp"

#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

namespace onering::io::detail {

/// "FILE: what" as an InputError (what() stays one line).
[[noreturn]] void fail(const std::string& file, const std::string& what);

/// A token as it may appear inside a one-line message: at most 40 characters, control characters as '?'.
std::string quote_token(std::string_view token);

/// A large byte buffer. Big ones are anonymous mappings advised to use transparent huge pages:
/// page faults, not parsing, dominated reading a 36 MB file on our VMs (one fault per 4 KiB).
class ByteBuffer {
 public:
  ByteBuffer() = default;
  explicit ByteBuffer(std::size_t capacity);
  ~ByteBuffer();
  ByteBuffer(ByteBuffer&& other) noexcept;
  ByteBuffer& operator=(ByteBuffer&& other) noexcept;
  ByteBuffer(const ByteBuffer&) = delete;
  ByteBuffer& operator=(const ByteBuffer&) = delete;
  [[nodiscard]] char* data() const { return data_; }
  [[nodiscard]] std::size_t capacity() const { return capacity_; }

 private:
  char* data_ = nullptr;
  std::size_t capacity_ = 0;
  std::size_t mapped_ = 0;  // bytes mapped with mmap, or 0 when allocated with new[]
};

/// A whole input file in memory (read with fread, no iostreams).
struct FileData {
  ByteBuffer bytes;
  std::size_t size = 0;
  [[nodiscard]] std::string_view view() const { return {bytes.data(), size}; }
};

/// Reads `file` completely.
/// \throws InputError "FILE: cannot open file: REASON" or "FILE: file is empty".
FileData load_file(const std::filesystem::path& file);

enum class NumberStatus : std::uint8_t { Ok, NotANumber, OutOfRange };

/// Strict std::from_chars parse: the whole token must be one number ("1.0abc" and "nan?" are not).
/// A leading '+' is accepted; "nan" and "inf" parse (the caller decides whether they are valid).
template <class T>
NumberStatus parse_number(std::string_view token, T& value) {
  const char* first = token.data();
  const char* last = first + token.size();
  if constexpr (std::is_floating_point_v<T>) {
    if (first != last && *first == '+' && last - first > 1 && first[1] != '-' && first[1] != '+') ++first;
  } else {
    if (first != last && *first == '+' && last - first > 1 && first[1] >= '0' && first[1] <= '9') ++first;
  }
  const auto [ptr, ec] = std::from_chars(first, last, value);
  if (ec == std::errc::result_out_of_range && ptr == last) return NumberStatus::OutOfRange;
  if (ec != std::errc() || ptr != last || first == last) return NumberStatus::NotANumber;
  return NumberStatus::Ok;
}

/// The message part for a token that did not parse: "non-numeric token 'abc'" or "number '1e999' is out of range".
std::string bad_number(std::string_view token, NumberStatus status);

/// Why a point with values v (x y z, then nx ny nz when `with_normals`) is invalid, or nullptr.
/// Positions are checked first, so the message names the coordinates when both are bad.
inline const char* invalid_reason(const double* v, bool with_normals) {
  if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
    return "coordinate is NaN or infinite (use --drop-invalid to drop such points)";
  if (with_normals && (!std::isfinite(v[3]) || !std::isfinite(v[4]) || !std::isfinite(v[5])))
    return "normal is NaN or infinite (use --drop-invalid to drop such points)";
  return nullptr;
}

/// Hints the kernel to back [p, p + bytes) with transparent huge pages (a no-op for small ranges).
/// Called on the freshly reserved storage of big output vectors, for the reason given at ByteBuffer.
void advise_huge_pages(const void* p, std::size_t bytes);

/// Reserves n points (and normals) in `points`, with advise_huge_pages on the storage.
void reserve_points(PointSet& points, std::size_t n, bool with_normals);

/// Throws "FILE: no points" when `points` is empty (saying so when every point was dropped as invalid).
void require_points(const std::string& file, const PointSet& points, std::size_t dropped_invalid);

/// Buffered output to a FILE*: callers ask for room, fill it and advance, so that rows are encoded
/// straight into one large buffer (no per-point allocation). Throws InputError on a failed write.
class OutputBuffer {
 public:
  OutputBuffer(std::FILE* file, const std::string& name);
  /// A pointer to at least n writable bytes (flushing first if needed).
  char* room(std::size_t n) {
    if (buffer_.capacity() - used_ < n) grow_or_flush(n);
    return buffer_.data() + used_;
  }
  /// Marks n bytes after the last room() pointer as written.
  void advance(std::size_t n) { used_ += n; }
  void write(std::string_view text);
  void flush();

 private:
  void grow_or_flush(std::size_t n);
  std::FILE* file_;
  const std::string& name_;
  ByteBuffer buffer_;
  std::size_t used_ = 0;
};

/// Writes `file` through `write` into a temporary file beside it (".NAME.tmp-PID-SEQ"), then renames
/// it over `file`. On any failure (or exception from `write`) the temporary file is removed and
/// InputError "FILE: cannot write file: REASON" is thrown; an existing `file` is left unchanged.
void write_atomically(const std::filesystem::path& file, const std::function<void(OutputBuffer&)>& write);

}  // namespace onering::io::detail
