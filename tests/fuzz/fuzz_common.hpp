#pragma once
// Shared by the libFuzzer targets of the readers (tests/fuzz/README.md): the input bytes as a
// file with a chosen extension, and the rule that a reader may only ever throw InputError.
// Anything else (another exception, a crash, a sanitizer report, a result that breaks the
// reader's documented guarantees) is a finding: the target aborts and libFuzzer keeps the input.

#include "onering/core/error.hpp"
#include "onering/core/point_set.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>

namespace onering::fuzz {

/// A per-process scratch file NAME.EXT in $TMPDIR (default /tmp), rewritten for every input.
inline std::filesystem::path scratch_file(const char* ext) {
  const char* tmp = std::getenv("TMPDIR");
  std::string dir = tmp != nullptr && *tmp != '\0' ? tmp : "/tmp";
  return std::filesystem::path(dir) / ("onering-fuzz-" + std::to_string(::getpid()) + ext);
}

inline std::filesystem::path write_scratch(const char* ext, const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path p = scratch_file(ext);
  std::FILE* f = std::fopen(p.c_str(), "wb");
  if (f == nullptr) std::abort();
  if (size != 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return p;
}

[[noreturn]] inline void finding(const char* what) {
  std::fprintf(stderr, "FUZZ FINDING: %s\n", what);
  std::abort();
}

/// Runs f(); InputError is the documented refusal and is fine, everything else is a finding.
template <class F>
void only_input_errors(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (what.empty() || what.find('\n') != std::string::npos) finding("InputError message is not one line");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "FUZZ FINDING: unexpected exception: %s\n", e.what());
    std::abort();
  }
}

/// What every successful point read guarantees: at least one point, finite values, normals
/// empty or one per point.
inline void check_points(const PointSet& p) {
  if (p.positions.empty()) finding("read succeeded with no points");
  if (!p.normals.empty() && p.normals.size() != p.positions.size()) finding("normals count != points");
  for (const auto& x : p.positions)
    if (!x.allFinite()) finding("a non-finite position was returned");
  for (const auto& n : p.normals)
    if (!n.allFinite()) finding("a non-finite normal was returned");
}

}  // namespace onering::fuzz
