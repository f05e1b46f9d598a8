#pragma once
/// \file param_table.hpp
/// A parameters struct as a table of named fields, for `--set name=value` and `onering params`:
/// each field's name, the paper's section, a one-line description, its value as text and a setter
/// from text. The analysis' and the orientation's tables are made of these.

#include "onering/core/error.hpp"

#include <functional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace onering {

/// The shortest text that reads back as the same double.
std::string param_number_text(double v);
/// A number: plain ("0.95", "1e-3") or an angle in pi ("pi", "pi/16", "0.8*pi", "2*pi/3").
/// \throws ParameterError naming the parameter.
double parse_param_number(std::string_view name, std::string_view text);
/// \throws ParameterError naming the parameter.
int parse_param_int(std::string_view name, std::string_view text);
/// "true", "1", "false" or "0". \throws ParameterError naming the parameter.
bool parse_param_bool(std::string_view name, std::string_view text);

/// One entry of a parameter table as text: the field's name as on the command line, its current
/// value, the paper's section ("-" when not in the paper), and a one-line description.
struct ParamInfo {
  std::string name, value, section, description;
};

template <class P>
struct ParamField {
  const char* name;
  const char* section;
  const char* description;
  std::function<std::string(const P&)> get;
  std::function<void(P&, std::string_view)> set;
};

template <class P, class T>
ParamField<P> int_param(const char* n, const char* sec, const char* d, T P::*m) {
  return {n, sec, d, [m](const P& p) { return std::to_string(p.*m); },
          [m, n](P& p, std::string_view v) {
            const int i = parse_param_int(n, v);
            if (std::is_unsigned_v<T> && i < 0)
              throw ParameterError("parameter " + std::string(n) + ": '" + std::string(v) + "' is negative");
            p.*m = static_cast<T>(i);
          }};
}
template <class P>
ParamField<P> real_param(const char* n, const char* sec, const char* d, double P::*m) {
  return {n, sec, d, [m](const P& p) { return param_number_text(p.*m); },
          [m, n](P& p, std::string_view v) { p.*m = parse_param_number(n, v); }};
}
template <class P>
ParamField<P> bool_param(const char* n, const char* sec, const char* d, bool P::*m) {
  return {n, sec, d, [m](const P& p) { return std::string(p.*m ? "true" : "false"); },
          [m, n](P& p, std::string_view v) { p.*m = parse_param_bool(n, v); }};
}

/// Every field of `table` with its value in `p`.
template <class P>
std::vector<ParamInfo> describe_param_fields(const std::vector<ParamField<P>>& table, const P& p) {
  std::vector<ParamInfo> out;
  for (const ParamField<P>& f : table) out.push_back({f.name, f.get(p), f.section, f.description});
  return out;
}

/// Sets the field `name` of `p` from `value`.
/// \throws ParameterError for an unknown name (pointing to `listing`, where they are listed) or a
/// value that does not parse.
template <class P>
void set_param_field(const std::vector<ParamField<P>>& table, P& p, std::string_view name, std::string_view value,
                     std::string_view listing) {
  for (const ParamField<P>& f : table)
    if (name == f.name) {
      f.set(p, value);
      return;
    }
  throw ParameterError("unknown parameter '" + std::string(name) + "' (" + std::string(listing) + " lists them)");
}

}  // namespace onering
