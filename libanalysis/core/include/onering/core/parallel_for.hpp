#pragma once
/// \file parallel_for.hpp
/// The per-element OpenMP loop every library uses: progress reporting, cancellation, and
/// exceptions carried out of the parallel region, written once.

#include "onering/core/run_control.hpp"

#include <omp.h>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <mutex>

namespace onering {

/// The number of threads a RunControl asks for (0 = OpenMP's default).
inline int thread_count(const RunControl& control) {
  return control.threads > 0 ? control.threads : omp_get_max_threads();
}

/// Calls body(i, thread_id) for i in [0, n) on thread_count(control) threads, dynamic schedule.
/// Reports progress from thread 0 every ~200 ms; throws Cancelled when the callback returns false.
/// An exception thrown by body stops the remaining iterations and is rethrown here (the first
/// one, when several threads throw). Results must not depend on the schedule: each i writes only
/// its own slots, and per-thread state is indexed by thread_id < thread_count(control).
template <class Body>
void parallel_for(std::size_t n, const RunControl& control, Body&& body, std::size_t chunk = 64) {
  std::atomic<std::size_t> done{0};
  std::atomic<bool> stop{false};
  bool cancelled = false;
  std::exception_ptr error;
  std::mutex error_mutex;
  auto last = std::chrono::steady_clock::now();
  const int threads = thread_count(control);
#pragma omp parallel for schedule(dynamic, chunk) num_threads(threads)
  for (std::int64_t s = 0; s < static_cast<std::int64_t>(n); ++s) {
    if (stop.load(std::memory_order_relaxed)) continue;
    try {
      body(static_cast<std::size_t>(s), omp_get_thread_num());
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      stop = true;
      continue;
    }
    const std::size_t d = done.fetch_add(1, std::memory_order_relaxed) + 1;
    if (control.progress && omp_get_thread_num() == 0 && d % chunk == 0) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last > std::chrono::milliseconds(200)) {
        last = now;
        if (!control.progress(static_cast<double>(d) / static_cast<double>(n))) {
          cancelled = true;  // only thread 0 writes it
          stop = true;
        }
      }
    }
  }
  if (error) std::rethrow_exception(error);
  if (cancelled) throw Cancelled();
  if (control.progress) control.progress(1.0);
}

}  // namespace onering
