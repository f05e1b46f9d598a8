#pragma once
// Progress on stderr for work that takes over a second: a self-updating line on a terminal,
// a line per 10% otherwise. Silent with --quiet.

#include "onering/core/run_control.hpp"

#include <chrono>
#include <string>

namespace onering::cli {

class Progress {
 public:
  Progress(std::string label, bool quiet);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  /// A RunControl whose progress callback reports here.
  [[nodiscard]] RunControl control(int threads);
  /// Ends the progress line (if one was printed).
  void done();

 private:
  void report(double fraction);
  std::string label_;
  bool quiet_, tty_, printed_ = false;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_;
};

/// Seconds since `start`.
double seconds_since(std::chrono::steady_clock::time_point start);

}  // namespace onering::cli
