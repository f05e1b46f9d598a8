#pragma once
// The benchmarks' one home for what they all report: output folders, CSV files, the paper's
// claims as PASS / FAIL / SKIP lines and claims.csv, number formatting, and plot scripts.

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace onering::cli {

/// printf into a std::string (one line of a table or a CSV field).
std::string fmt(const char* format, ...) __attribute__((format(printf, 1, 2)));

/// A CSV field in double quotes, inner quotes doubled.
std::string csv_quote(const std::string& s);
/// A word for /bin/sh in single quotes.
std::string shell_quote(const std::string& s);

/// Creates `dir` (and its parents); throws InputError naming it when that fails.
void make_output_dir(const std::filesystem::path& dir);

/// A CSV file written by a benchmark; throws InputError naming it when it cannot be written.
class CsvFile {
 public:
  /// Opens `file` and writes `comment` (verbatim, e.g. "# machine ...\n") and the header line.
  CsvFile(const std::filesystem::path& file, const std::string& header, const std::string& comment = {});
  /// One line: the fields separated by commas, each written with operator<<.
  template <class... T>
  void row(const T&... fields) {
    bool first = true;
    ((out_ << (first ? "" : ",") << fields, first = false), ...);
    out_ << '\n';
  }
  /// Closes the file; throws InputError if anything failed to be written.
  void close();

 private:
  std::filesystem::path file_;
  std::ofstream out_;
};

/// A claim of the paper (or of an issue) checked by a benchmark, with the figures behind it.
struct Claim {
  enum class Status : std::uint8_t { Pass, Fail, Skip };
  std::string id, text, figures;
  Status status = Status::Skip;
  /// Pass or Fail by `ok`; Skip when the data cannot decide (`applicable` false).
  static Status verdict(bool ok, bool applicable = true) {
    return !applicable ? Status::Skip : ok ? Status::Pass : Status::Fail;
  }
};

/// Prints every claim as "PASS claim (ID): TEXT (FIGURES)", then a count line, and writes
/// DIR/claims.csv (id,status,claim,figures). Returns the number of FAILs.
int report_claims(const std::vector<Claim>& claims, const std::filesystem::path& dir);

/// Runs scripts/SCRIPT DIR with Debian's python3 when matplotlib is there; else prints how to.
/// Returns true when the script ran and succeeded. `what` names the plot in the messages.
bool run_plot_script(const char* script, const std::filesystem::path& dir, bool quiet, const std::string& what);

/// Runs `command` through /bin/sh with stdout and stderr appended to `log`; returns its exit
/// status (-1 when it could not be started).
int run_logged(const std::string& command, const std::filesystem::path& log);

/// The value of KEY=VALUE on the last "TIMING ..." line of `log` (the referee's peer contract).
std::optional<double> timing_value(const std::filesystem::path& log, const std::string& key);

/// Vectors as text, "x y z" per line, shortest round-trip doubles (the referee's .xyz/.normals).
void write_vectors(const std::filesystem::path& file, const std::vector<Eigen::Vector3d>& v);
/// Reads such a file back; throws InputError naming it when a line is not three numbers.
std::vector<Eigen::Vector3d> read_vectors(const std::filesystem::path& file);

/// "optimised" or "debug": how this binary was built (benchmarks print it).
const char* build_kind();

}  // namespace onering::cli
