#pragma once
// Pieces shared by the subcommands: reading the input with the file named in every error.

#include "onering/core/io/point_io.hpp"

#include <filesystem>
#include <string>

namespace onering::cli {

/// Reads `file`; prints the dropped-invalid count unless quiet. Throws InputError naming the file.
io::ReadResult read_input(const std::filesystem::path& file, bool drop_invalid, bool quiet);

/// Runs f(); an InputError without the file name gets "FILE: " in front.
template <class F>
auto with_file_context(const std::filesystem::path& file, F&& f) -> decltype(f());

/// "12.3 k" style point rates.
std::string rate_text(double points_per_second);

/// A script of the evaluation (scripts/NAME): from $ONERING_SCRIPTS_DIR, else the source tree's
/// scripts/ (compile time), else scripts/ under the working directory.
std::filesystem::path find_script(const char* name);

/// The CPU's model name from /proc/cpuinfo ("unknown CPU" when it cannot be read).
std::string cpu_model();

}  // namespace onering::cli

#include "onering/core/error.hpp"

namespace onering::cli {
template <class F>
auto with_file_context(const std::filesystem::path& file, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    const std::string name = file.string();
    const std::string what = e.what();
    if (what.rfind(name, 0) == 0) throw;
    throw InputError(name + ": " + what);
  }
}
}  // namespace onering::cli
