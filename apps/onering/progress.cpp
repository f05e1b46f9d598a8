#include "progress.hpp"

#include "onering/core/io/point_io.hpp"

#include <unistd.h>
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>

namespace onering::cli {

namespace {
volatile std::sig_atomic_t received_signal = 0;

void record_signal(int sig) { received_signal = sig; }  // nothing else: async-signal-safe

// The first output may only be started before a signal; once one has been started, the others
// follow (they take milliseconds), so that a command leaves all of its outputs or none.
std::atomic<bool> writing{false};
void before_first_write() {
  if (writing.load()) return;
  check_interrupt();
  writing = true;
}
}  // namespace

bool outputs_started() { return writing.load(); }

void install_interrupt_handling() {
  struct sigaction sa {};
  sa.sa_handler = record_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART | SA_RESETHAND;  // no EINTR in reads and writes; a second signal kills
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  io::set_before_write_hook(&before_first_write);
}

int interrupt_signal() { return static_cast<int>(received_signal); }

void check_interrupt() {
  if (interrupt_signal() != 0) throw Cancelled();
}

Progress::Progress(std::string label, bool quiet)
    : label_(std::move(label)),
      show_(!quiet && ::isatty(STDERR_FILENO) != 0),
      after_s_(progress_after_seconds()),
      uncaught_(std::uncaught_exceptions()),
      start_(std::chrono::steady_clock::now()) {}

double progress_after_seconds() {
  const char* env = std::getenv("ONERING_PROGRESS_AFTER");
  if (env == nullptr || *env == '\0') return 1.0;
  char* end = nullptr;
  const double s = std::strtod(env, &end);
  // A malformed value must not silence progress or make it flood: it is ignored.
  return (*end == '\0' && std::isfinite(s) && s >= 0.0) ? s : 1.0;
}

Progress::~Progress() {
  if (std::uncaught_exceptions() > uncaught_) {
    if (printed_) std::fputc('\n', stderr);  // cut short: end the line, claim nothing
    printed_ = false;
  }
  done();
}

RunControl Progress::control(int threads) {
  RunControl c;
  c.threads = threads;
  c.progress = [this](double f) {
    if (show_) report(f);
    return interrupt_signal() == 0;
  };
  return c;
}

void Progress::report(double fraction) {
  const double t = seconds_since(start_);
  if (t < after_s_ || fraction >= 1.0) return;  // short work stays silent; done() ends the line
  const int percent = static_cast<int>(fraction * 100.0);
  std::fprintf(stderr, "\r%s: %3d%%  %.1f s", label_.c_str(), percent, t);
  printed_ = true;
  std::fflush(stderr);
}

void Progress::done() {
  if (printed_) {
    std::fprintf(stderr, "\r%s: 100%%  %.1f s\n", label_.c_str(), seconds_since(start_));
    printed_ = false;
  }
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace onering::cli
