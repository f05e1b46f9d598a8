// Parameter values as text (param_table.hpp).

#include "onering/core/param_table.hpp"

#include <charconv>
#include <numbers>

namespace onering {

std::string param_number_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

double parse_param_number(std::string_view name, std::string_view text) {
  // plain numbers, and "pi", "pi/N", "X*pi", "X*pi/N" for the angles
  std::string t(text);
  auto fail = [&]() -> double {
    throw ParameterError("parameter " + std::string(name) + ": '" + std::string(text) + "' is not a number");
  };
  auto plain = [&](std::string_view s) {
    double v = 0;
    const auto* end = s.data() + s.size();
    const auto r = std::from_chars(s.data(), end, v);
    if (r.ec != std::errc() || r.ptr != end) fail();
    return v;
  };
  const auto pi_at = t.find("pi");
  if (pi_at == std::string::npos) return plain(t);
  double factor = 1, divisor = 1;
  if (pi_at > 0) {
    if (t[pi_at - 1] != '*') fail();
    factor = plain(std::string_view(t).substr(0, pi_at - 1));
  }
  const std::string rest = t.substr(pi_at + 2);
  if (!rest.empty()) {
    if (rest[0] != '/') fail();
    divisor = plain(std::string_view(rest).substr(1));
  }
  return factor * std::numbers::pi / divisor;
}

int parse_param_int(std::string_view name, std::string_view text) {
  int v = 0;
  const auto* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, v);
  if (r.ec != std::errc() || r.ptr != end)
    throw ParameterError("parameter " + std::string(name) + ": '" + std::string(text) + "' is not an integer");
  return v;
}

bool parse_param_bool(std::string_view name, std::string_view text) {
  if (text == "true" || text == "1") return true;
  if (text == "false" || text == "0") return false;
  throw ParameterError("parameter " + std::string(name) + ": '" + std::string(text) + "' is not true or false");
}

}  // namespace onering
