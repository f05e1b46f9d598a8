// Issue 14's contract for every command that takes points (analyze, normals, orient, smooth, soup,
// repair, reconstruct), on degenerate and hostile inputs (docs/robustness.md):
//  - exit 0 with outputs that parse strictly and hold no NaN or Inf in any property, and nothing
//    on stderr (progress only goes to a terminal), or
//  - exit 1 with exactly one non-empty stderr line naming the input file, and the output folder
//    left as it was;
//  - never exit 2 or 3, never a signal, and a clean 60k-point sphere within 60 s.
// Also: SIGINT / SIGTERM during a long run exits 130 / 143 with one stderr line and no output,
// and progress appears on stderr when it is a terminal.

#include "onering/core/io/mesh_io.hpp"
#include "onering/core/io/point_io.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#ifndef ONERING_CLI
#error "ONERING_CLI must name the onering executable"
#endif

namespace onering {
namespace {

namespace fs = std::filesystem;
using Points = std::vector<Eigen::Vector3d>;

// ---------------------------------------------------------------------------------------------
// Running the tool with stdout and stderr apart, a deadline, and optionally a signal.

struct ToolRun {
  int code = -1;    ///< exit code, or -1 when killed by a signal
  int signal = 0;   ///< the signal that ended it
  std::string out, err;
  double seconds = 0;      ///< wall clock
  double cpu_seconds = 0;  ///< user + system time of the process and its threads
};

std::string slurp(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec) ? test::read_file(p) : std::string();
}

// The default deadline of run_tool: well past the contract's 60 s, and 10x that under ASan + UBSan,
// where the same work takes 20-25x as long (check_contract).
#ifdef ONERING_SANITIZED_BUILD
constexpr double kDeadline = 900;
#else
constexpr double kDeadline = 90;
#endif

/// Runs onering ARGS with stdout/stderr to files in `logs`. After `signal_after` seconds (< 0:
/// never) sends `sig`; kills the process after `deadline` seconds.
ToolRun run_tool(const std::vector<std::string>& args, const fs::path& logs, double deadline = kDeadline,
                 double signal_after = -1, int sig = SIGINT) {
  const fs::path out = logs / "stdout.txt", err = logs / "stderr.txt";
  std::vector<std::string> argv_s{ONERING_CLI};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = ::open("/dev/null", O_RDONLY);
    if (o < 0 || e < 0 || in < 0) ::_exit(127);
    ::dup2(in, 0);
    ::dup2(o, 1);
    ::dup2(e, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ToolRun r;
  if (pid < 0) return r;
  bool signalled = false;
  int status = 0;
  struct rusage usage {};
  for (;;) {
    const pid_t w = ::wait4(pid, &status, WNOHANG, &usage);
    if (w == pid) break;
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!signalled && signal_after >= 0 && t >= signal_after) {
      ::kill(pid, sig);
      signalled = true;
    }
    if (t > deadline) ::kill(pid, SIGKILL);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.cpu_seconds = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                  1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  if (WIFEXITED(status)) r.code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> v;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

// ---------------------------------------------------------------------------------------------
// Inputs

void write_xyz(const fs::path& file, const Points& p) {
  std::string s;
  char buf[128];
  for (const auto& q : p) {
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", q.x(), q.y(), q.z());
    s += buf;
  }
  test::write_file(file, s);
}

void write_ply(const fs::path& file, const Points& p) {
  io::PointTable t;
  t.positions = &p;
  io::write_point_ply(file, t);
}

Points sphere(std::size_t n, double r = 1, const Eigen::Vector3d& c = Eigen::Vector3d::Zero()) {
  Points p = test::sphere_points(n, r, 0, true);
  for (auto& q : p) q += c;
  return p;
}

Points plane_grid(int nx, int ny, double spacing, double z, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> j(-0.3, 0.3);
  Points p;
  for (int i = 0; i < nx; ++i)
    for (int k = 0; k < ny; ++k) p.emplace_back((i + j(rng)) * spacing, (k + j(rng)) * spacing, z);
  return p;
}

/// A named input file (written by `make` into the input folder) and the reason for the case.
struct Case {
  std::string name;                        ///< the file name, extension included
  std::function<void(const fs::path&)> make;
};

std::vector<Case> degenerate_cases() {
  std::vector<Case> c;
  auto pts = [](Points p) { return [p](const fs::path& f) { write_xyz(f, p); }; };
  c.push_back({"empty.xyz", [](const fs::path& f) { test::write_file(f, ""); }});
  c.push_back({"zero_points.xyz", [](const fs::path& f) { test::write_file(f, "# no points\n"); }});
  c.push_back({"zero_points.ply", [](const fs::path& f) {
                 test::write_file(f, "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float "
                                     "y\nproperty float z\nend_header\n");
               }});
  c.push_back({"one_point.xyz", pts({{1, 2, 3}})});
  c.push_back({"three_points.xyz", pts({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}})});
  c.push_back({"k_plus_1.xyz", pts(sphere(26))});  // k = 25: exactly k + 1
  c.push_back({"identical.xyz", pts(Points(500, Eigen::Vector3d(1, 2, 3)))});
  c.push_back({"duplicated_2_3.xyz", [](const fs::path& f) {
                 Points p;
                 const Points s = sphere(1500);
                 for (std::size_t i = 0; i < s.size(); ++i)
                   for (std::size_t k = 0; k < 2 + i % 2; ++k) p.push_back(s[i]);
                 write_xyz(f, p);
               }});
  c.push_back({"two_points_1000x.xyz", [](const fs::path& f) {
                 Points p;
                 for (int i = 0; i < 1000; ++i) {
                   p.emplace_back(0, 0, 0);
                   p.emplace_back(1, 1, 1);
                 }
                 write_xyz(f, p);
               }});
  c.push_back({"collinear.xyz", [](const fs::path& f) {
                 Points p;
                 for (int i = 0; i < 1000; ++i) p.emplace_back(0.01 * i, 0.02 * i, -0.005 * i);
                 write_xyz(f, p);
               }});
  c.push_back({"coplanar.xyz", pts(plane_grid(40, 40, 0.05, 0.5, 1))});
  c.push_back({"georef_1e7.ply", [](const fs::path& f) {
                 write_ply(f, sphere(2000, 5.0, {4.5e6, 1.2e7, 350.0}));
               }});
  c.push_back({"tiny_1e-7.xyz", pts(sphere(2000, 1e-7, {3e-7, 0, 0}))});
  c.push_back({"denormal.ply", [](const fs::path& f) { write_ply(f, sphere(2000, 1e-310)); }});
  c.push_back({"huge_1e308.ply", [](const fs::path& f) {
                 Points p = sphere(2000, 1.0);
                 for (auto& q : p) q *= 1.7e308;
                 write_ply(f, p);
               }});
  c.push_back({"nan.xyz", [](const fs::path& f) {
                 write_xyz(f, sphere(1000));
                 test::write_file(f, test::read_file(f) + "nan 0 0\n");
               }});
  c.push_back({"inf.ply", [](const fs::path& f) {
                 Points p = sphere(1000);
                 p[500].y() = -std::numeric_limits<double>::infinity();
                 write_ply(f, p);
               }});
  c.push_back({"far_outliers.xyz", [](const fs::path& f) {
                 Points p = sphere(2000);
                 for (int i = 0; i < 4; ++i) p.emplace_back(1e4 * (i + 1), -3e3 * i, 5e3);
                 write_xyz(f, p);
               }});
  c.push_back({"noise_3d.xyz", pts(test::random_cloud(2000, 7))});
  c.push_back({"two_sheets_1e-4.xyz", [](const fs::path& f) {
                 Points p = plane_grid(35, 35, 0.03, 0.0, 2);
                 const Points q = plane_grid(35, 35, 0.03, 1e-4, 3);
                 p.insert(p.end(), q.begin(), q.end());
                 write_xyz(f, p);
               }});
  c.push_back({"bad_format_version.ply", [](const fs::path& f) {
                 test::write_file(f, "ply\nformat ascii 2.0\nelement vertex 1\nproperty float x\nend_header\n1\n");
               }});
  c.push_back({"truncated_header.ply", [](const fs::path& f) {
                 test::write_file(f, "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty flo");
               }});
  c.push_back({"truncated_binary.ply", [](const fs::path& f) {
                 write_ply(f, sphere(1000));
                 const std::string s = test::read_file(f);
                 test::write_file(f, s.substr(0, s.size() - 1000));
               }});
  c.push_back({"garbage_header.off", [](const fs::path& f) { test::write_file(f, "OFF\n12 x 0\n1 2 3\n"); }});
  c.push_back({"binary_junk.xyz", [](const fs::path& f) { test::write_file(f, std::string("\x7f\x45\x4c\x46\x02\x01\x01\0\0\0", 10)); }});
  c.push_back({"unknown.foo", pts(sphere(500))});
  c.push_back({"a_directory.xyz", [](const fs::path& f) { fs::create_directories(f); }});
  return c;
}

// ---------------------------------------------------------------------------------------------
// The commands and their outputs

struct Command {
  std::string name;
  std::vector<std::string> outputs;  ///< output file names (all --ascii)
  bool mesh = false;                 ///< the first output is a mesh
  std::vector<std::string> extra;    ///< options besides input, outputs and --ascii
};

const std::vector<Command>& commands() {
  static const std::vector<Command> c = {
      {"analyze", {"analysis.ply", "rings.ply"}, false, {}},
      {"normals", {"normals.ply"}, false, {}},
      {"orient", {"oriented.ply"}, false, {}},
      {"smooth", {"smoothed.ply"}, false, {}},
      {"soup", {"soup.ply"}, true, {}},
#ifdef ONERING_TEST_WITH_REPAIR
      {"repair", {"repair.ply"}, true, {}},
#endif
      {"reconstruct", {"mesh.ply"}, true, {}},
  };
  return c;
}

const Command& command(const std::string& name) {
  for (const Command& c : commands())
    if (c.name == name) return c;
  throw std::runtime_error("no command " + name);
}

std::vector<std::string> arguments(const Command& c, const fs::path& input, const fs::path& out_dir) {
  std::vector<std::string> a{c.name, input.string(), "-o", (out_dir / c.outputs[0]).string(), "--ascii"};
  if (c.name == "analyze") {
    a.push_back("--rings");
    a.push_back((out_dir / c.outputs[1]).string());
  }
  a.insert(a.end(), c.extra.begin(), c.extra.end());
  return a;
}

/// Every number after end_header of an ASCII PLY file is finite (positions, normals, colours,
/// every scalar property and every list).
::testing::AssertionResult all_values_finite(const fs::path& file) {
  const std::string s = test::read_file(file);
  const std::size_t h = s.find("end_header\n");
  if (h == std::string::npos) return ::testing::AssertionFailure() << file << ": no end_header";
  const char* p = s.c_str() + h + 11;
  std::size_t count = 0;
  while (*p != '\0') {
    while (*p == ' ' || *p == '\n') ++p;
    if (*p == '\0') break;
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end == p) return ::testing::AssertionFailure() << file << ": not a number at value " << count;
    if (!std::isfinite(v))
      return ::testing::AssertionFailure() << file << ": value " << count << " is " << std::string(p, static_cast<std::size_t>(end - p));
    p = end;
    ++count;
  }
  return ::testing::AssertionSuccess();
}

/// The contract on one run. `what` names the case in failure messages.
void check_contract(const Command& c, const fs::path& input, const fs::path& out_dir,
                    const std::set<std::string>& before, const ToolRun& r, const std::string& what) {
  ASSERT_EQ(r.signal, 0) << what << ": killed by signal " << r.signal << "\n" << r.err;
  ASSERT_TRUE(r.code == 0 || r.code == 1) << what << ": exit " << r.code << "\nstderr: " << r.err;
  // 60 s on this machine: the wall clock, or, when other jobs share the cores, the CPU time (the
  // wall clock of an idle machine is at most about that). The budget is the release build's: under
  // ASan + UBSan the same work takes 20-25x as long (smooth on 2000 random points: 3.2 s, 75 s),
  // so the sanitizer run checks everything but the time (run_tool's deadline still catches a hang).
#ifndef ONERING_SANITIZED_BUILD
  EXPECT_TRUE(r.seconds < 60.0 || r.cpu_seconds < 60.0) << what << ": " << r.seconds << " s, " << r.cpu_seconds
                                                        << " s of CPU";
#endif
  if (r.code == 1) {
    const auto l = lines_of(r.err);
    ASSERT_EQ(l.size(), 1u) << what << ": stderr must be one line:\n" << r.err;
    EXPECT_FALSE(l[0].empty()) << what;
    EXPECT_NE(l[0].find(input.string()), std::string::npos) << what << ": the line must name the file: " << l[0];
    EXPECT_EQ(listing(out_dir), before) << what << ": the output folder changed on exit 1";
    return;
  }
  EXPECT_EQ(r.err, "") << what << ": exit 0 with stderr (progress only on a terminal)";
  for (const std::string& o : c.outputs) {
    const fs::path f = out_dir / o;
    ASSERT_TRUE(fs::is_regular_file(f)) << what << ": no output " << o;
    EXPECT_TRUE(all_values_finite(f)) << what;
  }
  const fs::path first = out_dir / c.outputs[0];
  try {
    if (c.mesh) {
      const TriangleSoup s = io::read_mesh(first);
      EXPECT_FALSE(s.faces.empty()) << what;
    } else {
      const io::ReadResult p = io::read_points(first);
      EXPECT_GT(p.points.size(), 0u) << what;
    }
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": the output does not read back strictly: " << e.what();
  }
  for (const auto& name : listing(out_dir))
    EXPECT_EQ(name.find(".tmp"), std::string::npos) << what << ": temporary file left: " << name;
}

/// Known failures of `reconstruct` (being finished elsewhere; reported, not fixed here): the
/// case is run and printed, but its contract is not asserted. Keep this list short and current.
const std::set<std::string>& known_reconstruct_failures() {
  static const std::set<std::string> s = {};
  return s;
}

/// What each case gives (docs/robustness.md). 1: a refusal; 0: a result; -1: either, as long as
/// the contract holds (the command decides from the geometry).
int expected_code(const std::string& cmd, const std::string& input) {
  static const std::set<std::string> refused = {
      "empty.xyz",           "zero_points.xyz",     "zero_points.ply",        "one_point.xyz",
      "three_points.xyz",    "identical.xyz",       "two_points_1000x.xyz",   "nan.xyz",
      "inf.ply",             "bad_format_version.ply", "truncated_header.ply", "truncated_binary.ply",
      "garbage_header.off",  "binary_junk.xyz",     "unknown.foo",            "a_directory.xyz",
      "huge_1e308.ply",      "denormal.ply"};
  if (refused.count(input)) return 1;
  static const std::set<std::string> analysed = {"k_plus_1.xyz",  "duplicated_2_3.xyz", "collinear.xyz",
                                                 "coplanar.xyz",  "georef_1e7.ply",     "tiny_1e-7.xyz",
                                                 "far_outliers.xyz", "noise_3d.xyz",    "two_sheets_1e-4.xyz"};
  const bool point_output = cmd == "analyze" || cmd == "normals" || cmd == "orient" || cmd == "smooth";
  if (point_output && analysed.count(input)) return 0;
  if (input == "duplicated_2_3.xyz" || input == "georef_1e7.ply" || input == "tiny_1e-7.xyz" ||
      input == "far_outliers.xyz")
    return 0;  // a closed, clean surface under every command
  return -1;
}

class Degenerate : public ::testing::TestWithParam<std::string> {};

TEST_P(Degenerate, EveryCaseExitsZeroOrOneUnderTheContract) {
  const Command& c = command(GetParam());
  test::TempDir dir;
  const fs::path in_dir = dir / "in", out_dir = dir / "out", logs = dir / "logs";
  fs::create_directories(in_dir);
  fs::create_directories(out_dir);
  fs::create_directories(logs);
  test::write_file(out_dir / "keep.txt", "an existing file in the output folder\n");
  const std::vector<Case> cases = degenerate_cases();
  for (const Case& k : cases) k.make(in_dir / k.name);
  for (const Case& k : cases) {
    const fs::path input = in_dir / k.name;
    for (const auto& name : listing(out_dir))
      if (name != "keep.txt") fs::remove_all(out_dir / name);
    const std::set<std::string> before = listing(out_dir);
    const ToolRun r = run_tool(arguments(c, input, out_dir), logs);
    const std::string what = c.name + " " + k.name + " (exit " + std::to_string(r.code) + ", " +
                             std::to_string(r.seconds).substr(0, 4) + " s)";
    std::printf("[ case     ] %s%s\n", what.c_str(), r.code == 1 ? (": " + lines_of(r.err).front()).c_str() : "");
    if (c.name == "reconstruct" && known_reconstruct_failures().count(k.name)) {
      std::printf("[ KNOWN    ] reconstruct %s: not asserted (known failure)\n", k.name.c_str());
      continue;
    }
    check_contract(c, input, out_dir, before, r, what);
    const int want = expected_code(c.name, k.name);
    if (want >= 0) {
      EXPECT_EQ(r.code, want) << what << "\n" << r.err;
    }
  }
}

TEST_P(Degenerate, DropInvalidDropsNanAndInfPoints) {
  const Command& c = command(GetParam());
  test::TempDir dir;
  const fs::path out_dir = dir / "out";
  fs::create_directories(out_dir);
  Points p = sphere(2000);
  write_xyz(dir / "nan.xyz", p);
  test::write_file(dir / "nan.xyz", test::read_file(dir / "nan.xyz") + "nan 1 2\n0 inf 0\n");
  std::vector<std::string> args = arguments(c, dir / "nan.xyz", out_dir);
  args.push_back("--drop-invalid");
  const ToolRun r = run_tool(args, dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("dropped 2 points"), std::string::npos) << r.err;
  for (const std::string& o : c.outputs) EXPECT_TRUE(all_values_finite(out_dir / o));
}

std::vector<std::string> command_names() {
  std::vector<std::string> n;
  for (const Command& c : commands()) n.push_back(c.name);
  return n;
}

INSTANTIATE_TEST_SUITE_P(Commands, Degenerate, ::testing::ValuesIn(command_names()),
                         [](const auto& i) { return i.param; });

// ---------------------------------------------------------------------------------------------
// A clean 60k-point sphere within 60 s, and progress only on a terminal

class CleanSphere : public ::testing::TestWithParam<std::string> {};

TEST_P(CleanSphere, SixtyThousandPointsWithinSixtySeconds) {
  const Command& c = command(GetParam());
  test::TempDir dir;
  const fs::path out_dir = dir / "out";
  fs::create_directories(out_dir);
  write_ply(dir / "sphere.ply", sphere(60000));
  std::vector<std::string> args = arguments(c, dir / "sphere.ply", out_dir);
  const ToolRun r = run_tool(args, dir.path(), 300);
  std::printf("[ timing   ] %s on 60000 points: %.1f s (%.1f s of CPU)\n", c.name.c_str(), r.seconds, r.cpu_seconds);
  if (c.name == "reconstruct" && known_reconstruct_failures().count("sphere_60k")) {
    GTEST_SKIP() << "known failure";
  }
  check_contract(c, dir / "sphere.ply", out_dir, {}, r, c.name + " sphere 60k");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out, "") << "the summary goes to stdout";
}

INSTANTIATE_TEST_SUITE_P(Commands, CleanSphere, ::testing::ValuesIn(command_names()),
                         [](const auto& i) { return i.param; });

/// Starts onering with stderr on a pseudo-terminal (stdout to /dev/null) and returns its pid;
/// `master` is the terminal's end to read. `progress_after` sets ONERING_PROGRESS_AFTER in the
/// child (empty: unset, the default second).
pid_t spawn_on_terminal(const std::vector<std::string>& args, const char* progress_after, int& master) {
  std::vector<std::string> argv_s{ONERING_CLI};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  master = -1;
  const pid_t pid = ::forkpty(&master, nullptr, nullptr, nullptr);
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1);  // stdout elsewhere: only stderr is the terminal
    if (*progress_after == '\0')
      ::unsetenv("ONERING_PROGRESS_AFTER");
    else
      ::setenv("ONERING_PROGRESS_AFTER", progress_after, 1);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

/// Runs onering with stderr on a pseudo-terminal; returns what the terminal showed.
std::string run_on_terminal(const std::vector<std::string>& args, int& code, const char* progress_after = "") {
  int master = -1;
  const pid_t pid = spawn_on_terminal(args, progress_after, master);
  std::string seen;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(master, buf, sizeof buf);
    if (n <= 0) break;  // EIO once the child closed the terminal
    seen.append(buf, static_cast<std::size_t>(n));
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(master);
  code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return seen;
}

TEST(Progress, GoesToStderrOnlyWhenItIsATerminal) {
  test::TempDir dir;
  write_ply(dir / "sphere.ply", sphere(30000));
  const std::vector<std::string> args{"analyze", (dir / "sphere.ply").string(), "-o", (dir / "a.ply").string(),
                                      "--threads", "1"};
  int code = -1;
  // Progress from the start, so that the line shows however fast the machine is.
  const std::string tty = run_on_terminal(args, code, "0");
  EXPECT_EQ(code, 0) << tty;
  EXPECT_NE(tty.find("analyze: "), std::string::npos) << tty;
  EXPECT_NE(tty.find("100%"), std::string::npos) << tty;
  const ToolRun piped = run_tool(args, dir.path());
  EXPECT_EQ(piped.code, 0);
  EXPECT_EQ(piped.err, "") << "no progress when stderr is not a terminal";
  EXPECT_NE(piped.out.find("wrote 30000 points"), std::string::npos) << piped.out;
  std::vector<std::string> quiet = args;
  quiet.push_back("-q");
  const std::string q = run_on_terminal(quiet, code, "0");
  EXPECT_EQ(code, 0);
  EXPECT_EQ(q.find("analyze: "), std::string::npos) << "--quiet: no progress, even on a terminal: " << q;
}

TEST(Progress, TheDelayCanBeMoved) {
  test::TempDir dir;
  write_ply(dir / "sphere.ply", sphere(30000));  // reports every 200 ms, and shows with a delay of 0
  const std::vector<std::string> args{
      "analyze", (dir / "sphere.ply").string(), "-o", (dir / "a.ply").string(), "--threads", "1"};
  int code = -1;
  const std::string late = run_on_terminal(args, code, "1e9");
  EXPECT_EQ(code, 0) << late;
  EXPECT_EQ(late.find("analyze: "), std::string::npos) << "ONERING_PROGRESS_AFTER=1e9: no line: " << late;
}

// ---------------------------------------------------------------------------------------------
// Interrupts

struct InterruptCase {
  std::string command;
  int sig;
  double after;                    ///< seconds after the start (when `marker` is empty)
  std::vector<std::string> extra;  ///< options that make the run long
  std::string marker = {};         ///< else: signal once the terminal shows this progress label
};

/// What a run on a terminal showed, and how it ended.
struct TerminalRun {
  int code = -1, signal = 0;
  bool marker_seen = false;
  std::string seen;
  double seconds = 0, signal_at = 0;
};

/// Runs onering with stderr on a pseudo-terminal (so that it shows progress) and sends `sig` as
/// soon as the terminal shows `marker`: a later stage is interrupted whatever the machine's speed.
TerminalRun run_on_terminal_until(const std::vector<std::string>& args, const std::string& marker, int sig,
                                  double timeout_s) {
  TerminalRun r;
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  int master = -1;
  // Progress from the start: on a fast machine a stage can take under the default second, and
  // its line would never show (the embedding of 60k points did, on the CI's machine).
  const pid_t pid = spawn_on_terminal(args, "0", master);
  bool killed_for_time = false;
  for (;;) {
    pollfd fd{master, POLLIN, 0};
    const int ready = ::poll(&fd, 1, 100);
    if (ready > 0) {
      char buf[4096];
      const ssize_t n = ::read(master, buf, sizeof buf);
      if (n <= 0) break;
      r.seen.append(buf, static_cast<std::size_t>(n));
      if (!r.marker_seen && r.seen.find(marker) != std::string::npos) {
        r.marker_seen = true;
        r.signal_at = elapsed();
        ::kill(pid, sig);
      }
    }
    if (elapsed() > timeout_s && !killed_for_time) {
      ::kill(pid, SIGKILL);
      killed_for_time = true;
    }
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(master);
  r.seconds = elapsed();
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  return r;
}

class Interrupt : public ::testing::TestWithParam<InterruptCase> {};

TEST_P(Interrupt, LeavesNoOutputAndExits128PlusTheSignal) {
  const InterruptCase& k = GetParam();
  const Command& c = command(k.command);
  test::TempDir dir;
  const fs::path out_dir = dir / "out";
  fs::create_directories(out_dir);
  test::write_file(out_dir / "keep.txt", "x\n");
  write_ply(dir / "sphere.ply", sphere(60000));
  std::vector<std::string> args = arguments(c, dir / "sphere.ply", out_dir);
  args.insert(args.end(), {"--threads", "1"});
  args.insert(args.end(), k.extra.begin(), k.extra.end());
  if (!k.marker.empty()) {
    const TerminalRun t = run_on_terminal_until(args, k.marker, k.sig, 120);
    std::printf("[ interrupt] %s at '%s' (%.1f s): exit %d in %.1f s\n", k.command.c_str(), k.marker.c_str(),
                t.signal_at, t.code, t.seconds);
    ASSERT_TRUE(t.marker_seen) << "the terminal never showed '" << k.marker << "': " << t.seen;
    ASSERT_EQ(t.signal, 0) << "killed by signal " << t.signal;
    EXPECT_EQ(t.code, 128 + k.sig) << t.seen;
    // The terminal also shows progress; the interrupt is the last line.
    std::string last = t.seen;
    while (!last.empty() && (last.back() == '\n' || last.back() == '\r')) last.pop_back();
    last = last.substr(last.find_last_of("\r\n") == std::string::npos ? 0 : last.find_last_of("\r\n") + 1);
    EXPECT_NE(last.find("interrupted"), std::string::npos) << t.seen;
    EXPECT_NE(last.find("no output was written"), std::string::npos) << t.seen;
    EXPECT_EQ(listing(out_dir), std::set<std::string>{"keep.txt"});
    EXPECT_LT(t.seconds, t.signal_at + 10.0) << "the work must stop soon after the signal";
    return;
  }
  const ToolRun r = run_tool(args, dir.path(), 60, k.after, k.sig);
  std::printf("[ interrupt] %s after %.1f s: exit %d in %.1f s: %s", k.command.c_str(), k.after, r.code, r.seconds,
              r.err.c_str());
  ASSERT_EQ(r.signal, 0) << "killed by signal " << r.signal;
  EXPECT_EQ(r.code, 128 + k.sig) << r.err << r.out;
  const auto l = lines_of(r.err);
  ASSERT_EQ(l.size(), 1u) << r.err;
  EXPECT_NE(l[0].find("interrupted"), std::string::npos) << l[0];
  EXPECT_NE(l[0].find("no output was written"), std::string::npos) << l[0];
  EXPECT_EQ(listing(out_dir), std::set<std::string>{"keep.txt"});
  EXPECT_LT(r.seconds, k.after + 10.0) << "the work must stop soon after the signal";
}

std::vector<InterruptCase> interrupt_cases() {
  std::vector<InterruptCase> v;
  int i = 0;
  for (const Command& c : commands()) {
    const int sig = i++ % 2 == 0 ? SIGINT : SIGTERM;
    v.push_back({c.name, sig, 1.0, {}});  // during the analysis
  }
  // Later stages: the filter (many iterations), the wrap (a small alpha), the embedding.
  // Each is signalled when its stage's progress line appears on the terminal.
  v.push_back({"smooth", SIGTERM, 0, {"--iterations", "100000", "--reanalyse-every", "0"}, "smooth: "});
#ifdef ONERING_TEST_WITH_REPAIR
  v.push_back({"repair", SIGINT, 0, {"--alpha", "0.3", "--min-alpha", "0"}, "wrap: "});
#endif
  v.push_back({"reconstruct", SIGTERM, 0, {}, "embed: "});
  return v;
}

INSTANTIATE_TEST_SUITE_P(Commands, Interrupt, ::testing::ValuesIn(interrupt_cases()), [](const auto& i) {
  return i.param.command + (i.param.sig == SIGINT ? "_SIGINT_" : "_SIGTERM_") +
         (i.param.marker.empty() ? std::to_string(static_cast<int>(i.param.after)) + "s" : std::string("in_its_stage"));
});

}  // namespace
}  // namespace onering
