#pragma once
/// \file run_control.hpp
/// How a long computation reports progress and how many threads it may use.

#include <functional>

namespace onering {

/// Passed to every long-running entry point. The defaults run silently on all cores.
struct RunControl {
  /// Number of OpenMP threads; 0 = OpenMP's default (all cores). Results do not depend on it.
  int threads = 0;
  /// Called from one thread with the fraction done in [0, 1], at most a few times per second.
  /// Return false to cancel; the entry point then throws onering::Cancelled.
  std::function<bool(double fraction)> progress;
};

/// The control of one part of a longer computation: its progress f in [0, 1] is reported as
/// from + (to - from) f of the whole, and a cancellation of the whole stops the part.
inline RunControl part_of(const RunControl& control, double from, double to) {
  RunControl c;
  c.threads = control.threads;
  if (control.progress) c.progress = [=](double f) { return control.progress(from + (to - from) * f); };
  return c;
}

/// Thrown when RunControl::progress asked to stop.
class Cancelled : public std::exception {
 public:
  const char* what() const noexcept override { return "cancelled"; }
};

}  // namespace onering
