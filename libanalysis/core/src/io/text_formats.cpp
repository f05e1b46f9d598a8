// Text point formats (XYZ / XYZN / PTS / PWN / TXT / CSV) and the vertices of OFF and OBJ meshes.
// The whole file is in memory; lines are found with memchr and numbers parsed with std::from_chars.
// Rules: docs/file-formats.md.

#include "io/text_formats.hpp"

#include "io/io_common.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <optional>

namespace onering::io::detail {
namespace {

constexpr bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string_view skip_bom(std::string_view data) {
  if (data.size() >= 3 && data.substr(0, 3) == "\xEF\xBB\xBF") data.remove_prefix(3);
  return data;
}

/// Lines of a text file, numbered from 1, without the '\n' (a trailing '\r' stays and counts as blank).
class Lines {
 public:
  explicit Lines(std::string_view data) : data_(data) {}
  bool next(std::string_view& line) {
    if (pos_ >= data_.size()) return false;
    const char* begin = data_.data() + pos_;
    const void* nl = std::memchr(begin, '\n', data_.size() - pos_);
    const std::size_t len =
        nl != nullptr ? static_cast<std::size_t>(static_cast<const char*>(nl) - begin) : data_.size() - pos_;
    line = std::string_view(begin, len);
    pos_ += len + 1;
    ++number_;
    return true;
  }
  [[nodiscard]] std::size_t number() const { return number_; }

 private:
  std::string_view data_;
  std::size_t pos_ = 0;
  std::size_t number_ = 0;
};

/// The first non-blank character of `line`, or '\0' for a blank line.
char first_char(std::string_view line) {
  for (const char c : line)
    if (!is_blank(c)) return c;
  return '\0';
}

std::string at_line(std::size_t line) { return "line " + std::to_string(line) + ": "; }

constexpr std::size_t kMaxColumns = 6;

/// The fields of one text line. Tokens beyond kMaxColumns are counted but not kept.
struct Fields {
  std::array<std::string_view, kMaxColumns> token{};
  std::size_t count = 0;
  bool empty_field = false;  // ",," or a leading / trailing comma
};

/// Splits on runs of spaces/tabs; a comma (with optional blanks around it) also separates, but two
/// commas, or a comma at the start or end of the line, leave an empty field.
Fields split_fields(std::string_view line, bool commas) {
  Fields f;
  std::size_t i = 0;
  const std::size_t n = line.size();
  auto skip_blanks = [&] {
    while (i < n && is_blank(line[i])) ++i;
  };
  skip_blanks();
  while (i < n) {
    if (commas && line[i] == ',') {
      f.empty_field = true;
      return f;
    }
    const std::size_t start = i;
    while (i < n && !is_blank(line[i]) && !(commas && line[i] == ',')) ++i;
    if (f.count < kMaxColumns) f.token[f.count] = line.substr(start, i - start);
    ++f.count;
    skip_blanks();
    if (i < n && commas && line[i] == ',') {
      ++i;
      skip_blanks();
      if (i == n) f.empty_field = true;
    }
  }
  return f;
}

bool is_numeric(std::string_view token) {
  double v = 0.0;
  return parse_number(token, v) != NumberStatus::NotANumber;
}

bool equals_ignoring_case(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return (x >= 'A' && x <= 'Z' ? x - 'A' + 'a' : x) == y;
         });
}

/// A CSV column-name line must name x,y,z or x,y,z,nx,ny,nz (quotes and case ignored).
void check_csv_header(const std::string& file, std::size_t line_no, std::string_view line, const Fields& f) {
  static constexpr std::array<std::string_view, 6> kNames = {"x", "y", "z", "nx", "ny", "nz"};
  static constexpr std::array<std::string_view, 6> kAlt = {"x", "y", "z", "normal_x", "normal_y", "normal_z"};
  bool ok = f.count == 3 || f.count == 6;
  for (std::size_t c = 0; ok && c < f.count; ++c) {
    std::string_view name = f.token[c];
    if (name.size() >= 2 && name.front() == '"' && name.back() == '"') name = name.substr(1, name.size() - 2);
    ok = equals_ignoring_case(name, kNames[c]) || equals_ignoring_case(name, kAlt[c]);
  }
  if (!ok)
    fail(file, at_line(line_no) + "column names '" + quote_token(line) +
                   "' are not x,y,z or x,y,z,nx,ny,nz (columns are read in that order)");
}

/// Adds one point (3 or 6 values) under the NaN/Inf policy; `prefix` names the line for errors.
void add_point(const std::string& file, std::size_t line_no, const double* v, bool with_normals,
               const ReadOptions& options, ReadResult& result) {
  if (const char* why = invalid_reason(v, with_normals)) {
    if (!options.drop_invalid) fail(file, at_line(line_no) + why);
    ++result.dropped_invalid;
    return;
  }
  result.points.positions.emplace_back(v[0], v[1], v[2]);
  if (with_normals) result.points.normals.emplace_back(v[3], v[4], v[5]);
}

/// Parses `n` tokens into v, or throws naming the line and the bad token.
void parse_values(const std::string& file, std::size_t line_no, const std::string_view* tokens, std::size_t n,
                  double* v) {
  for (std::size_t c = 0; c < n; ++c) {
    const NumberStatus st = parse_number(tokens[c], v[c]);
    if (st != NumberStatus::Ok) fail(file, at_line(line_no) + bad_number(tokens[c], st));
  }
}

}  // namespace

ReadResult read_text_points(const std::string& file, std::string_view data, bool csv, const ReadOptions& options) {
  data = skip_bom(data);
  ReadResult result;
  result.points.precision = Precision::Float64;
  std::size_t columns = 0;     // decided by the first data line
  std::size_t first_line = 0;  // the line that decided it
  std::size_t rows = 0;        // data lines, dropped ones included
  bool seen_content = false;
  std::optional<std::uint64_t> declared;  // from a point-count first line
  std::size_t declared_line = 0;

  Lines lines(data);
  std::string_view line;
  while (lines.next(line)) {
    const char c0 = first_char(line);
    if (c0 == '\0' || c0 == '#') continue;
    const std::size_t no = lines.number();
    const Fields f = split_fields(line, true);
    if (f.empty_field) fail(file, at_line(no) + "empty field (two separators with no value between them)");
    if (!seen_content) {
      seen_content = true;
      std::uint64_t count = 0;
      if (f.count == 1 && parse_number(f.token[0], count) == NumberStatus::Ok) {
        declared = count;
        declared_line = no;
        continue;
      }
    }
    if (columns == 0) {
      const std::size_t kept = std::min(f.count, kMaxColumns);
      if (csv && std::none_of(f.token.begin(), f.token.begin() + static_cast<std::ptrdiff_t>(kept), is_numeric)) {
        check_csv_header(file, no, line, f);
        columns = f.count;
        first_line = no;
        continue;
      }
      if (f.count != 3 && f.count != 6)
        fail(file, at_line(no) + "found " + std::to_string(f.count) + (f.count == 1 ? " column" : " columns") +
                       "; expected 3 (x y z) or 6 (x y z nx ny nz)");
      columns = f.count;
      first_line = no;
    } else if (f.count != columns) {
      fail(file, at_line(no) + "expected " + std::to_string(columns) + " columns like line " +
                     std::to_string(first_line) + ", found " + std::to_string(f.count));
    }
    if (rows == 0) {
      // Room for the whole file at this line length (the shortest possible line is "0 0 0").
      const std::size_t estimate =
          declared ? static_cast<std::size_t>(std::min<std::uint64_t>(*declared, data.size() / 6 + 1))
                   : data.size() / (line.size() + 1) + 1;
      reserve_points(result.points, estimate, columns == 6);
    }
    std::array<double, kMaxColumns> v{};
    parse_values(file, no, f.token.data(), columns, v.data());
    ++rows;
    add_point(file, no, v.data(), columns == 6, options, result);
  }
  if (declared && *declared != rows)
    fail(file, at_line(declared_line) + "the point count line says " + std::to_string(*declared) +
                   " points but the file has " + std::to_string(rows));
  result.format = columns == 6 ? "xyzn" : "xyz";
  require_points(file, result.points, result.dropped_invalid);
  return result;
}

namespace {

/// The next line with content, '#' comments removed; false at the end of the file.
bool next_off_line(Lines& lines, std::string_view& line) {
  while (lines.next(line)) {
    const std::size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    if (first_char(line) != '\0') return true;
  }
  return false;
}

/// Whitespace tokens of a line; up to kMaxColumns kept, all counted.
Fields split_blanks(std::string_view line) { return split_fields(line, false); }

}  // namespace

ReadResult read_off_vertices(const std::string& file, std::string_view data, const ReadOptions& options) {
  data = skip_bom(data);
  Lines lines(data);
  std::string_view line;
  if (!next_off_line(lines, line)) fail(file, "not an OFF file (no 'OFF' header line)");
  // The keyword, possibly followed by the counts on the same line.
  std::size_t i = 0;
  while (i < line.size() && is_blank(line[i])) ++i;
  std::size_t j = i;
  while (j < line.size() && !is_blank(line[j])) ++j;
  const std::string_view keyword = line.substr(i, j - i);
  bool with_normals = false;
  if (keyword == "OFF" || keyword == "COFF") {
    with_normals = false;
  } else if (keyword == "NOFF" || keyword == "CNOFF") {
    with_normals = true;
  } else if (keyword.size() > 3 && keyword.substr(keyword.size() - 3) == "OFF") {
    fail(file, at_line(lines.number()) + "unsupported OFF variant '" + quote_token(keyword) +
                   "' (supported: OFF, COFF, NOFF, CNOFF)");
  } else {
    fail(file, at_line(lines.number()) + "not an OFF file (the first line is '" + quote_token(keyword) +
                   "', expected 'OFF')");
  }
  std::string_view counts = line.substr(j);
  if (first_char(counts) == '\0') {
    if (!next_off_line(lines, line)) fail(file, at_line(lines.number()) + "no vertex / face / edge counts after 'OFF'");
    counts = line;
  }
  const std::size_t counts_line = lines.number();
  const Fields cf = split_blanks(counts);
  std::uint64_t nv = 0;
  std::uint64_t other = 0;
  const bool counts_ok = (cf.count == 2 || cf.count == 3) && parse_number(cf.token[0], nv) == NumberStatus::Ok &&
                         parse_number(cf.token[1], other) == NumberStatus::Ok &&
                         (cf.count == 2 || parse_number(cf.token[2], other) == NumberStatus::Ok);
  if (!counts_ok)
    fail(file,
         at_line(counts_line) + "expected the counts 'VERTICES FACES EDGES', found '" + quote_token(counts) + "'");

  ReadResult result;
  result.format = "off";
  result.points.precision = Precision::Float64;
  reserve_points(result.points, static_cast<std::size_t>(std::min<std::uint64_t>(nv, data.size() / 6 + 1)),
                 with_normals);
  const std::size_t need = with_normals ? 6 : 3;
  for (std::uint64_t v = 0; v < nv; ++v) {
    if (!next_off_line(lines, line))
      fail(file, at_line(counts_line) + "the header declares " + std::to_string(nv) +
                     " vertices but the file ends after " + std::to_string(v));
    const Fields f = split_blanks(line);
    if (f.count < need)
      fail(file, at_line(lines.number()) + "vertex " + std::to_string(v) + ": expected " + std::to_string(need) +
                     (with_normals ? " values (x y z nx ny nz)" : " coordinates") + ", found " +
                     std::to_string(f.count));
    std::array<double, kMaxColumns> values{};
    parse_values(file, lines.number(), f.token.data(), need, values.data());
    add_point(file, lines.number(), values.data(), with_normals, options, result);
  }
  require_points(file, result.points, result.dropped_invalid);
  return result;
}

ReadResult read_obj_vertices(const std::string& file, std::string_view data, const ReadOptions& options) {
  data = skip_bom(data);
  ReadResult result;
  result.format = "obj";
  result.points.precision = Precision::Float64;
  Lines lines(data);
  std::string_view line;
  while (lines.next(line)) {
    std::size_t i = 0;
    while (i < line.size() && is_blank(line[i])) ++i;
    if (i + 1 >= line.size() || line[i] != 'v' || !is_blank(line[i + 1])) continue;  // not a "v " line
    const Fields f = split_blanks(line.substr(i + 1));
    if (f.count < 3)
      fail(file, at_line(lines.number()) + "expected 'v x y z', found " + std::to_string(f.count) + " coordinates");
    std::array<double, 3> v{};
    parse_values(file, lines.number(), f.token.data(), 3, v.data());
    add_point(file, lines.number(), v.data(), false, options, result);
  }
  require_points(file, result.points, result.dropped_invalid);
  return result;
}

}  // namespace onering::io::detail
