#pragma once
/// \file error.hpp
/// The three tiers of failure (see docs/decisions.md, "Errors"):
///  - bad input files or parameters throw InputError / ParameterError with a one-line message that
///    names the file and the element (the CLI prints it and exits 1, or 2 for ParameterError);
///  - degenerate geometry at one point is not an error: it gets a defined fallback and a status;
///  - a broken internal invariant throws InternalError from ONERING_ASSERT, which is always on.

#include <stdexcept>
#include <string>

namespace onering {

/// Unreadable, malformed or unusable input data. what() is one line: "FILE: element: problem".
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A parameter outside its documented range (k < 3, wedges < 3, ...).
class ParameterError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// An internal invariant did not hold: a bug in OneRing, never the user's fault.
class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

namespace detail {
[[noreturn]] void assertion_failed(const char* expr, const char* file, int line);
}  // namespace detail

}  // namespace onering

/// Always-on invariant check (also in Release): throws onering::InternalError with file:line.
#define ONERING_ASSERT(cond) \
  ((cond) ? static_cast<void>(0) : ::onering::detail::assertion_failed(#cond, __FILE__, __LINE__))
