#pragma once
// Progress on stderr for work that takes over a second: a self-updating line, only when stderr
// is a terminal (never in a pipe or a log file). Silent with --quiet. ONERING_PROGRESS_AFTER=S
// (seconds, default 1) moves that second: the tests set 0, so that a stage's line shows however
// fast the machine is. Every RunControl made here
// also cancels the work once SIGINT or SIGTERM arrived (docs/robustness.md, "Interrupts").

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
  /// A RunControl whose progress callback reports here and returns false after a signal.
  [[nodiscard]] RunControl control(int threads);
  /// Ends the progress line (if one was printed).
  void done();

 private:
  void report(double fraction);
  std::string label_;
  bool show_, printed_ = false;
  double after_s_;  // work shorter than this stays silent
  int uncaught_;  // std::uncaught_exceptions() at construction: the destructor ends a line cut short
  std::chrono::steady_clock::time_point start_;
};

/// The seconds after which a step's progress shows: ONERING_PROGRESS_AFTER if it is a number
/// >= 0, else 1.
double progress_after_seconds();

/// Seconds since `start`.
double seconds_since(std::chrono::steady_clock::time_point start);

/// Installs the SIGINT and SIGTERM handlers (they only record the signal; a second one of the same
/// kind terminates at once) and the writers' hook (io::set_before_write_hook) that refuses to
/// start the outputs once a signal arrived. Called once, at the start of main().
void install_interrupt_handling();
/// The signal that arrived (SIGINT or SIGTERM), or 0.
int interrupt_signal();
/// Throws Cancelled when a signal arrived: for the steps between two progress reports.
void check_interrupt();
/// True once the command started writing its first output file.
bool outputs_started();

}  // namespace onering::cli
