#include "bench_report.hpp"

#include "cmd_common.hpp"

#include "onering/core/error.hpp"

#include <sys/wait.h>

#include <charconv>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>

namespace onering::cli {

namespace {
constexpr const char* kPython = "/usr/bin/python3";  // Debian's, whose python3-matplotlib we install

const char* status_text(Claim::Status s) {
  return s == Claim::Status::Pass ? "PASS" : s == Claim::Status::Fail ? "FAIL" : "SKIP";
}
}  // namespace

std::string fmt(const char* format, ...) {
  char buf[1024];
  va_list ap;
  va_start(ap, format);
  std::vsnprintf(buf, sizeof buf, format, ap);
  va_end(ap);
  return buf;
}

std::string csv_quote(const std::string& s) {
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

void make_output_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError(dir.string() + ": cannot create folder" + (ec ? ": " + ec.message() : std::string()));
}

CsvFile::CsvFile(const std::filesystem::path& file, const std::string& header, const std::string& comment)
    : file_(file), out_(file, std::ios::binary) {
  if (!out_) throw InputError(file.string() + ": cannot write file");
  out_ << comment << header << '\n';
}

void CsvFile::close() {
  out_.close();
  if (!out_) throw InputError(file_.string() + ": write failed");
}

int report_claims(const std::vector<Claim>& claims, const std::filesystem::path& dir) {
  CsvFile csv(dir / "claims.csv", "id,status,claim,figures");
  int pass = 0, fail = 0, skip = 0;
  std::printf("\nclaims\n");
  for (const Claim& c : claims) {
    csv.row(c.id, status_text(c.status), csv_quote(c.text), csv_quote(c.figures));
    std::printf("%s claim (%s): %s (%s)\n", status_text(c.status), c.id.c_str(), c.text.c_str(), c.figures.c_str());
    (c.status == Claim::Status::Pass ? pass : c.status == Claim::Status::Fail ? fail : skip) += 1;
  }
  csv.close();
  std::printf("claims: %d PASS, %d FAIL, %d SKIP (%s)\n", pass, fail, skip, (dir / "claims.csv").string().c_str());
  return fail;
}

bool run_plot_script(const char* script, const std::filesystem::path& dir, bool quiet, const std::string& what) {
  const std::filesystem::path path = find_script(script);
  const std::string cmd = std::string(kPython) + " " + shell_quote(path.string()) + " " + shell_quote(dir.string());
  const bool have = std::filesystem::is_regular_file(path) &&
                    std::system((std::string(kPython) + " -c 'import matplotlib' >/dev/null 2>&1").c_str()) == 0;
  if (!have) {
    std::printf("%s: matplotlib (Debian: python3-matplotlib) or %s not found; draw it with:\n  %s\n", what.c_str(),
                path.string().c_str(), cmd.c_str());
    return false;
  }
  const int rc = std::system((cmd + (quiet ? " >/dev/null 2>&1" : " 1>&2")).c_str());
  if (rc != 0) std::printf("%s: '%s' failed (exit %d)\n", what.c_str(), cmd.c_str(), rc);
  return rc == 0;
}

int run_logged(const std::string& command, const std::filesystem::path& log) {
  const int rc = std::system((command + " >>" + shell_quote(log.string()) + " 2>&1").c_str());
  if (rc == -1) return -1;
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128 + (WIFSIGNALED(rc) ? WTERMSIG(rc) : 0);
}

std::optional<double> timing_value(const std::filesystem::path& log, const std::string& key) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.rfind("TIMING ", 0) == 0) last = line;
  const std::string needle = " " + key + "=";
  const std::size_t at = last.find(needle);
  if (at == std::string::npos) return std::nullopt;
  try {
    return std::stod(last.substr(at + needle.size()));
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

void write_vectors(const std::filesystem::path& file, const std::vector<Eigen::Vector3d>& v) {
  std::ofstream out(file, std::ios::binary);
  char buf[96];
  for (const Eigen::Vector3d& p : v) {
    char* e = std::to_chars(buf, buf + 32, p.x()).ptr;
    *e++ = ' ';
    e = std::to_chars(e, e + 32, p.y()).ptr;
    *e++ = ' ';
    e = std::to_chars(e, e + 32, p.z()).ptr;
    *e++ = '\n';
    out.write(buf, e - buf);
  }
  out.close();
  if (!out) throw InputError(file.string() + ": cannot write file");
}

std::vector<Eigen::Vector3d> read_vectors(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open file");
  std::vector<Eigen::Vector3d> v;
  std::string line;
  std::size_t no = 0;
  while (std::getline(in, line)) {
    ++no;
    double x, y, z;
    if (std::sscanf(line.c_str(), "%lf %lf %lf", &x, &y, &z) != 3)
      throw InputError(file.string() + ": line " + std::to_string(no) + ": expected three numbers");
    v.emplace_back(x, y, z);
  }
  return v;
}

const char* build_kind() {
#ifdef NDEBUG
  return "optimised";
#else
  return "debug";
#endif
}

}  // namespace onering::cli
