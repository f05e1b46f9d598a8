// PLY header parser, reader (ascii / binary little- and big-endian) and writer.
// Format summary and error behaviour: docs/file-formats.md.

#include "io/ply.hpp"

#include "io/io_common.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cstring>
#include <limits>
#include <optional>
#include <span>
#include <utility>

namespace onering::io::detail {
namespace {

constexpr std::size_t type_size(PlyType t) {
  switch (t) {
    case PlyType::Int8:
    case PlyType::UInt8:
      return 1;
    case PlyType::Int16:
    case PlyType::UInt16:
      return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32:
      return 4;
    case PlyType::Float64:
      return 8;
  }
  return 0;
}

constexpr bool is_integer(PlyType t) { return t != PlyType::Float32 && t != PlyType::Float64; }

constexpr std::string_view type_name(PlyType t) {
  switch (t) {
    case PlyType::Int8:
      return "char";
    case PlyType::UInt8:
      return "uchar";
    case PlyType::Int16:
      return "short";
    case PlyType::UInt16:
      return "ushort";
    case PlyType::Int32:
      return "int";
    case PlyType::UInt32:
      return "uint";
    case PlyType::Float32:
      return "float";
    case PlyType::Float64:
      return "double";
  }
  return "?";
}

std::optional<PlyType> parse_type(std::string_view s) {
  static constexpr std::pair<std::string_view, PlyType> kNames[] = {
      {"char", PlyType::Int8},      {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
      {"uint8", PlyType::UInt8},    {"short", PlyType::Int16},     {"int16", PlyType::Int16},
      {"ushort", PlyType::UInt16},  {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
      {"int32", PlyType::Int32},    {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
      {"float", PlyType::Float32},  {"float32", PlyType::Float32}, {"double", PlyType::Float64},
      {"float64", PlyType::Float64}};
  for (const auto& [name, type] : kNames)
    if (name == s) return type;
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Header

enum class PlyFormat : std::uint8_t { Ascii, BinaryLE, BinaryBE };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Float32;  // the item type for lists
  bool is_list = false;
  PlyType count_type = PlyType::UInt8;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  bool has_lists = false;
  std::size_t row_size = 0;  // bytes per binary row when !has_lists

  [[nodiscard]] int find(std::string_view n) const {
    for (std::size_t i = 0; i < properties.size(); ++i)
      if (properties[i].name == n) return static_cast<int>(i);
    return -1;
  }
};

struct PlyHeader {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  std::size_t data_offset = 0;  // first byte after the end_header line
  std::size_t lines = 0;        // header lines, so that ASCII data lines are numbered on from it

  [[nodiscard]] const PlyElement* find(std::string_view n) const {
    for (const auto& e : elements)
      if (e.name == n) return &e;
    return nullptr;
  }
};

constexpr bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/// Whitespace tokenizer over one line.
class Tokens {
 public:
  explicit Tokens(std::string_view line) : line_(line) {}
  /// The next token, or an empty view at the end of the line.
  std::string_view next() {
    while (pos_ < line_.size() && is_blank(line_[pos_])) ++pos_;
    const std::size_t start = pos_;
    while (pos_ < line_.size() && !is_blank(line_[pos_])) ++pos_;
    return line_.substr(start, pos_ - start);
  }
  /// Tokens in the whole line.
  [[nodiscard]] std::size_t count() const {
    Tokens t(line_);
    std::size_t n = 0;
    while (!t.next().empty()) ++n;
    return n;
  }

 private:
  std::string_view line_;
  std::size_t pos_ = 0;
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

PlyHeader parse_header(const std::string& file, std::string_view data) {
  PlyHeader h;
  std::size_t pos = 0;
  std::size_t line_no = 0;
  bool have_format = false;
  auto line_fail = [&](const std::string& what) {
    fail(file, "header: line " + std::to_string(line_no) + ": " + what);
  };
  for (;;) {
    if (pos >= data.size()) fail(file, "header: no 'end_header' line");
    const std::size_t nl = data.find('\n', pos);
    std::string_view line = trim(data.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos));
    pos = nl == std::string_view::npos ? data.size() : nl + 1;
    ++line_no;
    if (line_no == 1) {
      if (line != "ply") fail(file, "header: not a PLY file (the first line is not 'ply')");
      continue;
    }
    Tokens tok(line);
    const std::string_view keyword = tok.next();
    if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "end_header") break;
    if (keyword == "format") {
      const std::string_view f = tok.next();
      const std::string_view version = tok.next();
      if (have_format) line_fail("second 'format' line");
      if (f == "ascii")
        h.format = PlyFormat::Ascii;
      else if (f == "binary_little_endian")
        h.format = PlyFormat::BinaryLE;
      else if (f == "binary_big_endian")
        h.format = PlyFormat::BinaryBE;
      else
        line_fail("unknown format '" + quote_token(f) +
                  "' (expected ascii, binary_little_endian or binary_big_endian)");
      if (version != "1.0" || !tok.next().empty()) line_fail("expected 'format " + std::string(f) + " 1.0'");
      have_format = true;
    } else if (keyword == "element") {
      PlyElement e;
      e.name = std::string(tok.next());
      const std::string_view count = tok.next();
      if (e.name.empty() || count.empty() || !tok.next().empty()) line_fail("expected 'element NAME COUNT'");
      if (parse_number(count, e.count) != NumberStatus::Ok)
        line_fail("element " + e.name + ": count '" + quote_token(count) + "' is not a non-negative integer");
      h.elements.push_back(std::move(e));
    } else if (keyword == "property") {
      if (h.elements.empty()) line_fail("property before any element");
      PlyProperty p;
      const std::string_view t = tok.next();
      if (t == "list") {
        const std::string_view ct = tok.next();
        const std::string_view it = tok.next();
        p.name = std::string(tok.next());
        if (p.name.empty() || !tok.next().empty()) line_fail("expected 'property list COUNT_TYPE ITEM_TYPE NAME'");
        const auto count_type = parse_type(ct);
        const auto item_type = parse_type(it);
        if (!count_type || !is_integer(*count_type))
          line_fail("list count type '" + quote_token(ct) + "' is not an integer PLY type");
        if (!item_type) line_fail("unknown property type '" + quote_token(it) + "'");
        p.is_list = true;
        p.count_type = *count_type;
        p.type = *item_type;
      } else {
        p.name = std::string(tok.next());
        if (t.empty() || p.name.empty() || !tok.next().empty()) line_fail("expected 'property TYPE NAME'");
        const auto type = parse_type(t);
        if (!type) line_fail("unknown property type '" + quote_token(t) + "'");
        p.type = *type;
      }
      h.elements.back().properties.push_back(std::move(p));
    } else {
      line_fail("unknown keyword '" + quote_token(keyword) + "'");
    }
  }
  if (!have_format) fail(file, "header: no 'format' line");
  for (auto& e : h.elements) {
    for (const auto& p : e.properties) {
      e.has_lists = e.has_lists || p.is_list;
      e.row_size += p.is_list ? 0 : type_size(p.type);
    }
  }
  h.data_offset = pos;
  h.lines = line_no;
  return h;
}

// ---------------------------------------------------------------------------------------------
// Data

template <class U>
U byteswap(U u) {
  if constexpr (sizeof(U) == 2) return static_cast<U>(__builtin_bswap16(u));
  if constexpr (sizeof(U) == 4) return __builtin_bswap32(u);
  if constexpr (sizeof(U) == 8) return __builtin_bswap64(u);
  return u;
}

template <class T, bool Swap>
T load(const char* p) {
  if constexpr (sizeof(T) == 1) {
    T v;
    std::memcpy(&v, p, 1);
    return v;
  } else {
    using U = std::conditional_t<sizeof(T) == 2, std::uint16_t,
                                 std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>;
    U u;
    std::memcpy(&u, p, sizeof(U));
    if constexpr (Swap) u = byteswap(u);
    return std::bit_cast<T>(u);
  }
}

// One value of type t at p, as R: double for scalar properties, std::int64_t for list counts and
// indices (the header parser only lets integer types reach those).
template <class R, bool Swap>
R decode(const char* p, PlyType t) {
  switch (t) {
    case PlyType::Int8:
      return static_cast<R>(load<std::int8_t, Swap>(p));
    case PlyType::UInt8:
      return static_cast<R>(load<std::uint8_t, Swap>(p));
    case PlyType::Int16:
      return static_cast<R>(load<std::int16_t, Swap>(p));
    case PlyType::UInt16:
      return static_cast<R>(load<std::uint16_t, Swap>(p));
    case PlyType::Int32:
      return static_cast<R>(load<std::int32_t, Swap>(p));
    case PlyType::UInt32:
      return static_cast<R>(load<std::uint32_t, Swap>(p));
    case PlyType::Float32:
      if constexpr (std::is_floating_point_v<R>) return static_cast<R>(load<float, Swap>(p));
      break;
    case PlyType::Float64:
      if constexpr (std::is_floating_point_v<R>) return static_cast<R>(load<double, Swap>(p));
      break;
  }
  return R{0};
}

constexpr std::size_t kMaxSlots = 8;
using RowValues = std::array<double, kMaxSlots>;

/// "vertex 12" (binary) or "vertex 12 (line 31)" (ASCII).
std::string where(const PlyElement& e, std::uint64_t row, std::size_t line) {
  std::string s = e.name + " " + std::to_string(row);
  if (line != 0) s += " (line " + std::to_string(line) + ")";
  return s;
}

/// Walks the data section element by element. For the element being read, scalar property p is
/// decoded into values[slots[p]] when slots[p] >= 0, and the list property `list_property` (if
/// >= 0) is captured as integers; everything else is skipped. on_row(row, values, list, line) is
/// called for each row (line is 0 in binary files).
class PlyDataReader {
 public:
  PlyDataReader(const std::string& file, const PlyHeader& header, std::string_view data)
      : file_(file), header_(header), data_(data), pos_(header.data_offset), line_no_(header.lines) {}

  template <class OnRow>
  void read(const PlyElement& e, std::span<const int> slots, int list_property, OnRow&& on_row) {
    switch (header_.format) {
      case PlyFormat::Ascii:
        read_ascii(e, slots, list_property, on_row);
        break;
      case PlyFormat::BinaryLE:
        if constexpr (std::endian::native == std::endian::little)
          read_binary<false>(e, slots, list_property, on_row);
        else
          read_binary<true>(e, slots, list_property, on_row);
        break;
      case PlyFormat::BinaryBE:
        if constexpr (std::endian::native == std::endian::big)
          read_binary<false>(e, slots, list_property, on_row);
        else
          read_binary<true>(e, slots, list_property, on_row);
        break;
    }
    last_ = &e;
  }

  void skip(const PlyElement& e) {
    read(e, {}, -1, [](std::uint64_t, const RowValues&, std::span<const std::int64_t>, std::size_t) {});
  }

  /// After the last element: nothing may follow (binary), or only blank lines (ASCII).
  void finish() {
    if (header_.format != PlyFormat::Ascii) {
      if (pos_ != data_.size()) {
        const std::string after = last_ != nullptr ? "after element " + last_->name : "after the header";
        fail(file_,
             after + ": " + std::to_string(data_.size() - pos_) + " bytes of unexpected data at the end of the file");
      }
      return;
    }
    std::size_t extra = 0;
    std::string_view line;
    while (next_line(line)) ++extra;
    if (extra != 0) {
      if (last_ == nullptr) fail(file_, "header: no elements declared but " + std::to_string(extra) + " data lines");
      fail(file_, "header: element " + last_->name + " count " + std::to_string(last_->count) + " but " +
                      std::to_string(last_->count + extra) + " data lines");
    }
  }

 private:
  [[noreturn]] void truncated(const PlyElement& e, std::uint64_t row, std::size_t element_start,
                              const std::string& total) {
    fail(file_, where(e, row, 0) + ": truncated binary data (file ends after " +
                    std::to_string(data_.size() - element_start) + total + " bytes of element " + e.name + ")");
  }

  template <bool Swap, class OnRow>
  void read_binary(const PlyElement& e, std::span<const int> slots, int list_property, OnRow& on_row) {
    const std::size_t start = pos_;
    const std::size_t available = data_.size() - pos_;
    RowValues values{};
    if (!e.has_lists) {
      // Fixed-size rows: check the whole element at once, then decode only the wanted fields.
      const std::size_t row = e.row_size;
      if (row != 0 && e.count > available / row) {
        const std::uint64_t complete = available / row;
        const bool fits = e.count <= std::numeric_limits<std::uint64_t>::max() / row;
        truncated(e, complete, start, fits ? " of " + std::to_string(e.count * row) : "");
      }
      const std::size_t bytes = static_cast<std::size_t>(e.count) * row;
      struct Field {
        std::size_t offset;
        PlyType type;
        int slot;
      };
      std::array<Field, kMaxSlots> fields{};
      std::size_t n_fields = 0;
      std::size_t offset = 0;
      for (std::size_t p = 0; p < e.properties.size(); ++p) {
        if (p < slots.size() && slots[p] >= 0 && n_fields < kMaxSlots)
          fields[n_fields++] = {offset, e.properties[p].type, slots[p]};
        offset += type_size(e.properties[p].type);
      }
      if (n_fields != 0) {
        const char* base = data_.data() + pos_;
        for (std::uint64_t r = 0; r < e.count; ++r) {
          const char* rp = base + r * row;
          for (std::size_t f = 0; f < n_fields; ++f)
            values[static_cast<std::size_t>(fields[f].slot)] = decode<double, Swap>(rp + fields[f].offset, fields[f].type);
          on_row(r, values, std::span<const std::int64_t>{}, std::size_t{0});
        }
      }
      pos_ += bytes;
      return;
    }
    // Rows with lists: walk property by property.
    for (std::uint64_t r = 0; r < e.count; ++r) {
      list_.clear();
      for (std::size_t p = 0; p < e.properties.size(); ++p) {
        const PlyProperty& prop = e.properties[p];
        if (!prop.is_list) {
          const std::size_t sz = type_size(prop.type);
          if (data_.size() - pos_ < sz) truncated(e, r, start, "");
          if (p < slots.size() && slots[p] >= 0)
            values[static_cast<std::size_t>(slots[p])] = decode<double, Swap>(data_.data() + pos_, prop.type);
          pos_ += sz;
          continue;
        }
        const std::size_t csz = type_size(prop.count_type);
        if (data_.size() - pos_ < csz) truncated(e, r, start, "");
        const std::int64_t n = decode<std::int64_t, Swap>(data_.data() + pos_, prop.count_type);
        pos_ += csz;
        if (n < 0) fail(file_, where(e, r, 0) + ": negative list count " + std::to_string(n) + " for " + prop.name);
        const std::size_t isz = type_size(prop.type);
        if (static_cast<std::uint64_t>(n) > (data_.size() - pos_) / isz) truncated(e, r, start, "");
        if (static_cast<int>(p) == list_property) {
          for (std::int64_t i = 0; i < n; ++i)
            list_.push_back(decode<std::int64_t, Swap>(data_.data() + pos_ + static_cast<std::size_t>(i) * isz, prop.type));
        }
        pos_ += static_cast<std::size_t>(n) * isz;
      }
      on_row(r, values, std::span<const std::int64_t>(list_), std::size_t{0});
    }
  }

  /// The next line that is not blank; false at the end of the data.
  bool next_line(std::string_view& line) {
    while (pos_ < data_.size()) {
      const char* begin = data_.data() + pos_;
      const void* nl = std::memchr(begin, '\n', data_.size() - pos_);
      const std::size_t len =
          nl != nullptr ? static_cast<std::size_t>(static_cast<const char*>(nl) - begin) : data_.size() - pos_;
      line = std::string_view(begin, len);
      pos_ += len + (nl != nullptr ? 1 : 0);
      ++line_no_;
      for (const char c : line)
        if (!is_blank(c)) return true;
    }
    return false;
  }

  template <class OnRow>
  void read_ascii(const PlyElement& e, std::span<const int> slots, int list_property, OnRow& on_row) {
    RowValues values{};
    std::string_view line;
    for (std::uint64_t r = 0; r < e.count; ++r) {
      if (!next_line(line))
        fail(file_, "header: element " + e.name + " count " + std::to_string(e.count) + " but " + std::to_string(r) +
                        " data lines");
      Tokens tok(line);
      std::size_t used = 0;
      auto row_fail = [&](const std::string& what) { fail(file_, where(e, r, line_no_) + ": " + what); };
      auto take = [&]() {
        const std::string_view t = tok.next();
        if (t.empty()) {
          const std::size_t found = Tokens(line).count();
          if (e.has_lists)
            row_fail(std::to_string(found) + " values are too few for the properties of element " + e.name);
          row_fail("expected " + std::to_string(e.properties.size()) + " values, found " + std::to_string(found));
        }
        ++used;
        return t;
      };
      list_.clear();
      for (std::size_t p = 0; p < e.properties.size(); ++p) {
        const PlyProperty& prop = e.properties[p];
        if (!prop.is_list) {
          const std::string_view t = take();
          if (p < slots.size() && slots[p] >= 0) {
            double v = 0.0;
            NumberStatus st;
            if (prop.type == PlyType::Float32) {
              float f = 0.0F;
              st = parse_number(t, f);
              v = f;
            } else {
              st = parse_number(t, v);
            }
            if (st != NumberStatus::Ok) row_fail(prop.name + ": " + bad_number(t, st));
            values[static_cast<std::size_t>(slots[p])] = v;
          }
          continue;
        }
        const std::string_view ct = take();
        std::int64_t n = 0;
        if (parse_number(ct, n) != NumberStatus::Ok || n < 0)
          row_fail(prop.name + ": list count '" + quote_token(ct) + "' is not a non-negative integer");
        const bool capture = static_cast<int>(p) == list_property;
        for (std::int64_t i = 0; i < n; ++i) {
          const std::string_view t = take();
          if (!capture) continue;
          std::int64_t v = 0;
          if (parse_number(t, v) != NumberStatus::Ok)
            row_fail(prop.name + ": '" + quote_token(t) + "' is not an integer");
          list_.push_back(v);
        }
      }
      if (!tok.next().empty()) {
        const std::size_t found = Tokens(line).count();
        row_fail("expected " + std::to_string(used) + " values, found " + std::to_string(found));
      }
      on_row(r, values, std::span<const std::int64_t>(list_), line_no_);
    }
  }

  const std::string& file_;
  const PlyHeader& header_;
  std::string_view data_;
  std::size_t pos_;
  std::size_t line_no_;
  const PlyElement* last_ = nullptr;
  std::vector<std::int64_t> list_;  // reused for every row
};

/// Where x y z (and nx ny nz) live in the vertex element.
struct VertexLayout {
  std::vector<int> slots;  // per vertex property: 0..5, or -1
  bool has_normals = false;
  Precision precision = Precision::Float64;
};

VertexLayout vertex_layout(const std::string& file, const PlyElement& vertex) {
  VertexLayout layout;
  layout.slots.assign(vertex.properties.size(), -1);
  auto scalar = [&](std::string_view name) {
    const int i = vertex.find(name);
    if (i >= 0 && vertex.properties[static_cast<std::size_t>(i)].is_list)
      fail(file, "header: property " + std::string(name) + " of element vertex is a list");
    return i;
  };
  const std::array<int, 3> xyz = {scalar("x"), scalar("y"), scalar("z")};
  for (std::size_t c = 0; c < 3; ++c) {
    if (xyz[c] < 0) fail(file, std::string("header: element vertex has no property ") + "xyz"[c]);
    layout.slots[static_cast<std::size_t>(xyz[c])] = static_cast<int>(c);
  }
  std::array<int, 3> n = {scalar("nx"), scalar("ny"), scalar("nz")};
  if (n[0] < 0 && n[1] < 0 && n[2] < 0) n = {scalar("normal_x"), scalar("normal_y"), scalar("normal_z")};
  if (n[0] >= 0 && n[1] >= 0 && n[2] >= 0) {
    layout.has_normals = true;
    for (std::size_t c = 0; c < 3; ++c) layout.slots[static_cast<std::size_t>(n[c])] = static_cast<int>(3 + c);
  }
  layout.precision = vertex.properties[static_cast<std::size_t>(xyz[0])].type == PlyType::Float32 ? Precision::Float32
                                                                                                  : Precision::Float64;
  return layout;
}

/// A reserve() size that a hostile header count cannot blow up: rows need >= 1 byte (binary rows
/// were checked against the file size) or 2 bytes per property (ASCII).
std::size_t plausible_rows(const PlyHeader& h, const PlyElement& e, std::size_t data_size) {
  const std::size_t per_row =
      std::max<std::size_t>(1, h.format == PlyFormat::Ascii ? 2 * e.properties.size() : e.row_size);
  return static_cast<std::size_t>(std::min<std::uint64_t>(e.count, data_size / per_row + 1));
}

const char* format_name(PlyFormat f) {
  switch (f) {
    case PlyFormat::Ascii:
      return "ply-ascii";
    case PlyFormat::BinaryLE:
      return "ply-binary-le";
    case PlyFormat::BinaryBE:
      return "ply-binary-be";
  }
  return "ply";
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Readers

ReadResult read_ply_points(const std::string& file, std::string_view data, const ReadOptions& options) {
  const PlyHeader header = parse_header(file, data);
  const PlyElement* vertex = header.find("vertex");
  if (vertex == nullptr) fail(file, "header: no 'vertex' element");
  const VertexLayout layout = vertex_layout(file, *vertex);

  ReadResult result;
  result.format = format_name(header.format);
  PointSet& points = result.points;
  points.precision = layout.precision;
  const std::size_t reserve = plausible_rows(header, *vertex, data.size());
  reserve_points(points, reserve, layout.has_normals);

  PlyDataReader reader(file, header, data);
  for (const PlyElement& e : header.elements) {
    if (&e != vertex) {
      reader.skip(e);
      continue;
    }
    reader.read(e, layout.slots, -1,
                [&](std::uint64_t row, const RowValues& v, std::span<const std::int64_t>, std::size_t line) {
                  if (const char* why = invalid_reason(v.data(), layout.has_normals)) {
                    if (!options.drop_invalid) fail(file, where(e, row, line) + ": " + why);
                    ++result.dropped_invalid;
                    return;
                  }
                  points.positions.emplace_back(v[0], v[1], v[2]);
                  if (layout.has_normals) points.normals.emplace_back(v[3], v[4], v[5]);
                });
  }
  reader.finish();
  require_points(file, points, result.dropped_invalid);
  return result;
}

PlyPointsAndLists read_ply_lists(const std::string& file, std::string_view data, const std::string& list_element,
                                 const std::vector<std::string>& list_names, const char* missing) {
  const PlyHeader header = parse_header(file, data);
  const PlyElement* vertex = header.find("vertex");
  if (vertex == nullptr) fail(file, "header: no 'vertex' element");
  const PlyElement* lists = header.find(list_element);
  if (lists == nullptr && missing != nullptr) fail(file, missing);
  const VertexLayout layout = vertex_layout(file, *vertex);
  int list = -1;
  if (lists != nullptr) {
    for (const std::string& name : list_names)
      if (list < 0) list = lists->find(name);
    if (list < 0 || !lists->properties[static_cast<std::size_t>(list)].is_list)
      fail(file, "header: element " + list_element + " has no list property " + list_names.front());
    if (!is_integer(lists->properties[static_cast<std::size_t>(list)].type))
      fail(file, "header: property " + lists->properties[static_cast<std::size_t>(list)].name + " of element " +
                     list_element + " is not an integer list");
  }
  if (vertex->count > std::numeric_limits<std::uint32_t>::max())
    fail(file, "header: element vertex count " + std::to_string(vertex->count) + " exceeds 2^32 - 1");
  const auto n = static_cast<std::int64_t>(vertex->count);

  PlyPointsAndLists out;
  out.format = format_name(header.format);
  out.points.precision = layout.precision;
  const std::size_t reserve = plausible_rows(header, *vertex, data.size());
  reserve_points(out.points, reserve, layout.has_normals);
  out.offsets.push_back(0);
  if (lists != nullptr) out.offsets.reserve(plausible_rows(header, *lists, data.size()) + 1);

  PlyDataReader reader(file, header, data);
  const std::vector<int> no_scalars(lists != nullptr ? lists->properties.size() : 0, -1);
  for (const PlyElement& e : header.elements) {
    if (&e == vertex) {
      reader.read(e, layout.slots, -1,
                  [&](std::uint64_t row, const RowValues& v, std::span<const std::int64_t>, std::size_t line) {
                    if (invalid_reason(v.data(), layout.has_normals) != nullptr)
                      fail(file, where(e, row, line) + ": coordinate or normal is NaN or infinite");
                    out.points.positions.emplace_back(v[0], v[1], v[2]);
                    if (layout.has_normals) out.points.normals.emplace_back(v[3], v[4], v[5]);
                  });
    } else if (&e == lists) {
      reader.read(e, no_scalars, list,
                  [&](std::uint64_t row, const RowValues&, std::span<const std::int64_t> idx, std::size_t line) {
                    for (const std::int64_t j : idx) {
                      if (j < 0 || j >= n)
                        fail(file, where(e, row, line) + ": vertex index " + std::to_string(j) + " out of range (" +
                                       std::to_string(n) + " vertices)");
                      out.indices.push_back(static_cast<std::uint32_t>(j));
                    }
                    out.offsets.push_back(static_cast<std::uint32_t>(out.indices.size()));
                  });
    } else {
      reader.skip(e);
    }
  }
  reader.finish();
  require_points(file, out.points, 0);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Writer

namespace {

double column_value(const PlyColumn& c, std::size_t i) {
  switch (c.source) {
    case PlyColumn::Source::Double:
      return static_cast<const double*>(c.data)[i * c.stride];
    case PlyColumn::Source::Byte:
      return static_cast<double>(static_cast<const std::uint8_t*>(c.data)[i * c.stride]);
    case PlyColumn::Source::ListSize: {
      const auto* offsets = static_cast<const std::uint32_t*>(c.data);
      return static_cast<double>(offsets[i + 1] - offsets[i]);
    }
  }
  return 0.0;
}

template <class T>
T clamp_integer(double v) {
  if (!(v == v)) return 0;  // NaN
  constexpr auto lo = static_cast<double>(std::numeric_limits<T>::min());
  constexpr auto hi = static_cast<double>(std::numeric_limits<T>::max());
  return static_cast<T>(std::clamp(std::nearbyint(v), lo, hi));
}

template <class T>
char* store_le(char* p, T v) {
  if constexpr (std::endian::native == std::endian::big && sizeof(T) > 1) {
    using U = std::conditional_t<sizeof(T) == 2, std::uint16_t,
                                 std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>;
    const U u = byteswap(std::bit_cast<U>(v));
    std::memcpy(p, &u, sizeof(U));
  } else {
    std::memcpy(p, &v, sizeof(T));
  }
  return p + sizeof(T);
}

char* encode_binary(char* p, PlyType t, double v) {
  switch (t) {
    case PlyType::Int8:
      return store_le(p, clamp_integer<std::int8_t>(v));
    case PlyType::UInt8:
      return store_le(p, clamp_integer<std::uint8_t>(v));
    case PlyType::Int16:
      return store_le(p, clamp_integer<std::int16_t>(v));
    case PlyType::UInt16:
      return store_le(p, clamp_integer<std::uint16_t>(v));
    case PlyType::Int32:
      return store_le(p, clamp_integer<std::int32_t>(v));
    case PlyType::UInt32:
      return store_le(p, clamp_integer<std::uint32_t>(v));
    case PlyType::Float32:
      return store_le(p, static_cast<float>(v));
    case PlyType::Float64:
      return store_le(p, v);
  }
  return p;
}

constexpr std::size_t kAsciiNumberBound = 32;  // longest shortest-round-trip double is 24 characters

char* encode_ascii(char* p, PlyType t, double v) {
  char* const end = p + kAsciiNumberBound;
  std::to_chars_result r{};
  switch (t) {
    case PlyType::Float32:
      r = std::to_chars(p, end, static_cast<float>(v));
      break;
    case PlyType::Float64:
      r = std::to_chars(p, end, v);
      break;
    case PlyType::Int8:
      r = std::to_chars(p, end, clamp_integer<std::int8_t>(v));
      break;
    case PlyType::UInt8:
      r = std::to_chars(p, end, clamp_integer<std::uint8_t>(v));
      break;
    case PlyType::Int16:
      r = std::to_chars(p, end, clamp_integer<std::int16_t>(v));
      break;
    case PlyType::UInt16:
      r = std::to_chars(p, end, clamp_integer<std::uint16_t>(v));
      break;
    case PlyType::Int32:
      r = std::to_chars(p, end, clamp_integer<std::int32_t>(v));
      break;
    case PlyType::UInt32:
      r = std::to_chars(p, end, clamp_integer<std::uint32_t>(v));
      break;
  }
  return r.ptr;
}

std::span<const std::uint32_t> list_row(const PlyIndexList& l, std::size_t i) {
  if (l.indices == nullptr) return {};
  if (l.offsets == nullptr) return {l.indices + i * l.fixed_size, l.fixed_size};
  return {l.indices + l.offsets[i], l.offsets[i + 1] - l.offsets[i]};
}

void write_rows(OutputBuffer& out, const PlyElementOut& e, bool ascii) {
  std::size_t row_bound = 0;
  for (const auto& c : e.columns) row_bound += ascii ? kAsciiNumberBound + 1 : type_size(c.type);
  row_bound += 1;  // '\n'
  const bool has_list = e.list.indices != nullptr;
  for (std::size_t i = 0; i < e.count; ++i) {
    const std::span<const std::uint32_t> ring = list_row(e.list, i);
    const std::size_t list_bound = !has_list ? 0 : (ascii ? 12 * (ring.size() + 1) : 1 + 4 * ring.size());
    char* const start = out.room(row_bound + list_bound);
    char* p = start;
    if (ascii) {
      for (std::size_t c = 0; c < e.columns.size(); ++c) {
        if (c != 0) *p++ = ' ';
        p = encode_ascii(p, e.columns[c].type, column_value(e.columns[c], i));
      }
      if (has_list) {
        if (!e.columns.empty()) *p++ = ' ';
        p = std::to_chars(p, p + 12, ring.size()).ptr;
        for (const std::uint32_t j : ring) {
          *p++ = ' ';
          p = std::to_chars(p, p + 11, j).ptr;
        }
      }
      *p++ = '\n';
    } else {
      for (const auto& c : e.columns) p = encode_binary(p, c.type, column_value(c, i));
      if (has_list) {
        p = store_le(p, static_cast<std::uint8_t>(ring.size()));
        for (const std::uint32_t j : ring) p = store_le(p, static_cast<std::int32_t>(j));
      }
    }
    out.advance(static_cast<std::size_t>(p - start));
  }
}

}  // namespace

void write_ply(OutputBuffer& out, const std::vector<PlyElementOut>& elements, bool ascii) {
  std::string header = "ply\nformat ";
  header += ascii ? "ascii" : "binary_little_endian";
  header += " 1.0\ncomment generated by onering\n";
  for (const auto& e : elements) {
    header += "element " + e.name + " " + std::to_string(e.count) + "\n";
    for (const auto& c : e.columns) {
      header += "property ";
      header += type_name(c.type);
      header += " " + c.name + "\n";
    }
    if (e.list.indices != nullptr) header += "property list uchar int " + e.list.name + "\n";
  }
  header += "end_header\n";
  out.write(header);
  for (const auto& e : elements) write_rows(out, e, ascii);
}

}  // namespace onering::io::detail

namespace onering::io {

PlyColumn PlyColumn::of_vec3(std::string name, PlyType type, const std::vector<Eigen::Vector3d>& v, int c) {
  return {std::move(name), type, Source::Double, v.empty() ? nullptr : v.front().data() + c, 3};
}

PlyColumn PlyColumn::of_doubles(std::string name, PlyType type, const std::vector<double>& v) {
  return {std::move(name), type, Source::Double, v.data(), 1};
}

PlyColumn PlyColumn::of_bytes(std::string name, PlyType type, const std::uint8_t* first, std::size_t stride) {
  return {std::move(name), type, Source::Byte, first, stride};
}

PlyColumn PlyColumn::of_list_sizes(std::string name, const std::vector<std::uint32_t>& offsets) {
  return {std::move(name), PlyType::Int32, Source::ListSize, offsets.data(), 1};
}

void add_position_columns(PlyElementOut& e, const std::vector<Eigen::Vector3d>& p, Precision precision) {
  const PlyType t = precision == Precision::Float32 ? PlyType::Float32 : PlyType::Float64;
  e.columns.push_back(PlyColumn::of_vec3("x", t, p, 0));
  e.columns.push_back(PlyColumn::of_vec3("y", t, p, 1));
  e.columns.push_back(PlyColumn::of_vec3("z", t, p, 2));
}

void add_normal_columns(PlyElementOut& e, const std::vector<Eigen::Vector3d>& n) {
  e.columns.push_back(PlyColumn::of_vec3("nx", PlyType::Float32, n, 0));
  e.columns.push_back(PlyColumn::of_vec3("ny", PlyType::Float32, n, 1));
  e.columns.push_back(PlyColumn::of_vec3("nz", PlyType::Float32, n, 2));
}

void add_colour_columns(PlyElementOut& e, const std::vector<std::array<std::uint8_t, 3>>& c) {
  const std::uint8_t* first = c.empty() ? nullptr : c.front().data();
  e.columns.push_back(PlyColumn::of_bytes("red", PlyType::UInt8, first, 3));
  e.columns.push_back(PlyColumn::of_bytes("green", PlyType::UInt8, first ? first + 1 : nullptr, 3));
  e.columns.push_back(PlyColumn::of_bytes("blue", PlyType::UInt8, first ? first + 2 : nullptr, 3));
}

void write_ply(const std::filesystem::path& file, const std::vector<PlyElementOut>& elements,
               const WriteOptions& options) {
  detail::write_atomically(file, [&](detail::OutputBuffer& out) { detail::write_ply(out, elements, options.ascii); });
}

PlyPointsAndLists read_ply_points_and_lists(const std::filesystem::path& file, const std::string& list_element,
                                            const std::vector<std::string>& list_names, const char* missing) {
  const detail::FileData data = detail::load_file(file);
  return detail::read_ply_lists(file.string(), data.view(), list_element, list_names, missing);
}

}  // namespace onering::io
