// The onering command line: exit codes, errors that name file and element and leave no output,
// and outputs that do not depend on the thread count.

#include "onering/analysis/io/analysis_io.hpp"

#include "cli_run.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <string>

#ifndef ONERING_CLI
#error "ONERING_CLI must name the onering executable"
#endif

namespace onering {
namespace {

using test::CliRun;

CliRun run(const std::string& args) { return test::run_cli(ONERING_CLI, args); }

// A torus sampled on a jittered grid, as XYZ text: enough points for k = 25 everywhere.
std::string torus_xyz(int nu, int nv) {
  std::ostringstream s;
  s.precision(17);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * std::numbers::pi * (i + 0.3 * std::sin(7.0 * j + i)) / nu;
      const double v = 2 * std::numbers::pi * (j + 0.3 * std::cos(5.0 * i + j)) / nv;
      s << (1 + 0.4 * std::cos(v)) * std::cos(u) << ' ' << (1 + 0.4 * std::cos(v)) * std::sin(u) << ' '
        << 0.4 * std::sin(v) << '\n';
    }
  return s.str();
}

TEST(Cli, HelpListsTheWorkingSubcommandsAndExitsZero) {
  const CliRun r = run("--help");
  EXPECT_EQ(r.code, 0);
  for (const char* cmd : {"analyze", "normals", "info", "params", "bench"})
    EXPECT_NE(r.out.find(cmd), std::string::npos) << cmd;
  for (const char* cmd : {"analyze", "normals", "info", "params", "bench"})
    EXPECT_EQ(run(std::string(cmd) + " --help").code, 0) << cmd;
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("no-such-command").code, 2);
  EXPECT_EQ(run("analyze").code, 2);  // missing input and output
  EXPECT_EQ(run("normals in.xyz -o out.ply --method nonsense").code, 2);
  EXPECT_EQ(run("analyze in.xyz -o out.ply --k 1").code, 2);
  EXPECT_EQ(run("analyze in.xyz -o out.ply --set no_such_param=3").code, 2);
  EXPECT_EQ(run("analyze in.xyz -o out.ply --features nonsense").code, 2);
}

TEST(Cli, BadInputExitsOneNamesTheFileAndLeavesNoOutput) {
  test::TempDir dir;
  test::write_file(dir / "bad.xyz", "0 0 0\n1 0 0\n0 1 zero\n");
  test::write_file(dir / "few.xyz", "0 0 0\n1 0 0\n0 1 0\n1 1 0\n0 0 1\n");
  test::write_file(dir / "nan.xyz", torus_xyz(12, 8) + "nan 0 0\n");
  struct Case {
    std::string input, must_contain;
  };
  const std::vector<Case> cases = {
      {"missing.xyz", "missing.xyz"},
      {"bad.xyz", "line 3"},
      {"few.xyz", "smaller"},         // fewer points than k + 1: suggests a smaller k
      {"nan.xyz", "--drop-invalid"},  // NaN rejected by default
  };
  for (const Case& c : cases) {
    const std::string out = (dir / "out.ply").string();
    const CliRun r = run("analyze " + (dir / c.input).string() + " -o " + out);
    EXPECT_EQ(r.code, 1) << c.input << ": " << r.out;
    EXPECT_NE(r.out.find(c.input), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(c.must_contain), std::string::npos) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << "one line: " << r.out;
    const auto left = dir.files();
    EXPECT_EQ(std::find(left.begin(), left.end(), "out.ply"), left.end()) << c.input;
    for (const auto& f : left) EXPECT_EQ(f.find(".tmp"), std::string::npos) << "temp file left: " << f;
  }
  // --drop-invalid reports the dropped point and succeeds
  const CliRun ok =
      run("analyze " + (dir / "nan.xyz").string() + " -o " + (dir / "out.ply").string() + " --drop-invalid");
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_NE(ok.out.find("dropped 1"), std::string::npos) << ok.out;
}

TEST(Cli, OutputsAreByteIdenticalForOneAndTwoThreadsAndAcrossRuns) {
  test::TempDir dir;
  test::write_file(dir / "torus.xyz", torus_xyz(60, 30));
  const std::string in = (dir / "torus.xyz").string();
  for (const std::string method : {"onering", "svd", "quadratic", "cubic"}) {
    ASSERT_EQ(run("normals " + in + " -o " + (dir / "a.ply").string() + " -q --threads 1 --method " + method).code, 0);
    ASSERT_EQ(run("normals " + in + " -o " + (dir / "b.ply").string() + " -q --threads 2 --method " + method).code, 0);
    EXPECT_EQ(test::read_file(dir / "a.ply"), test::read_file(dir / "b.ply")) << method;
  }
  ASSERT_EQ(run("analyze " + in + " -o " + (dir / "a.ply").string() + " --rings " + (dir / "ra.ply").string() +
                " -q --threads 1")
                .code,
            0);
  ASSERT_EQ(run("analyze " + in + " -o " + (dir / "b.ply").string() + " --rings " + (dir / "rb.ply").string() +
                " -q --threads 2")
                .code,
            0);
  ASSERT_EQ(run("analyze " + in + " -o " + (dir / "c.ply").string() + " -q --threads 2").code, 0);
  const std::string a = test::read_file(dir / "a.ply");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, test::read_file(dir / "b.ply"));
  EXPECT_EQ(a, test::read_file(dir / "c.ply"));
  EXPECT_EQ(test::read_file(dir / "ra.ply"), test::read_file(dir / "rb.ply"));
}

TEST(Cli, InfoReadsBackTheOneRingsFile) {
  test::TempDir dir;
  test::write_file(dir / "torus.xyz", torus_xyz(40, 20));
  ASSERT_EQ(run("analyze " + (dir / "torus.xyz").string() + " -o " + (dir / "a.ply").string() + " --rings " +
                (dir / "r.ply").string() + " -q")
                .code,
            0);
  const CliRun r = run("info " + (dir / "r.ply").string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("one-rings   800"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("empty 0"), std::string::npos) << r.out;
}

TEST(Cli, ParamsListsThePapersDefaults) {
  const CliRun r = run("params");
  EXPECT_EQ(r.code, 0);
  for (const char* line : {"wedges", "min_normal_dot", "restarts", "bowl_flat_angle"})
    EXPECT_NE(r.out.find(line), std::string::npos) << line;
  EXPECT_NE(r.out.find("0.95 "), std::string::npos);  // the validation dot of section 4
}

TEST(Cli, OrientationParametersReachTheOrientation) {
  test::TempDir dir;
  test::write_file(dir / "torus.xyz", torus_xyz(40, 20));
  const std::string in = (dir / "torus.xyz").string(), out = (dir / "o.ply").string();
  const CliRun plain = run("orient " + in + " -o " + out);
  ASSERT_EQ(plain.code, 0) << plain.out;
  EXPECT_NE(plain.out.find(" 0 point(s) could not be oriented"), std::string::npos) << plain.out;
  // A volume ratio of 1 leaves no component a decided outside: every point is flagged.
  const CliRun all = run("orient " + in + " -o " + out + " --orient-set min_volume_ratio=1");
  ASSERT_EQ(all.code, 0) << all.out;
  EXPECT_NE(all.out.find("800 point(s) could not be oriented"), std::string::npos) << all.out;
  // Bad names and values are usage errors that name what was wrong, before any input is read.
  struct Case {
    std::string set, must_contain;
  };
  for (const Case& c : {Case{"no_such=1", "no_such"}, Case{"visibility_step=0", "visibility_step"},
                        Case{"min_component=-3", "min_component"}, Case{"visibility_weight", "NAME=VALUE"},
                        Case{"winding_weight=lots", "winding_weight"}}) {
    const CliRun r = run("orient missing.xyz -o " + out + " --orient-set " + c.set);
    EXPECT_EQ(r.code, 2) << c.set << ": " << r.out;
    EXPECT_NE(r.out.find(c.must_contain), std::string::npos) << r.out;
  }
  // Only the commands that orient take them.
  EXPECT_EQ(run("smooth " + in + " -o " + out + " --orient-set visibility_weight=0").code, 2);
}

TEST(Cli, TheParametersPageIsTheCommandsTable) {
  // docs/parameters.md says its table is `onering params --markdown`; a field added without
  // regenerating it (as noise_up_* once were) fails here.
  const CliRun r = run("params --markdown");
  ASSERT_EQ(r.code, 0);
  const std::string page = test::read_file(std::filesystem::path(ONERING_DATA_DIR) / ".." / "docs" / "parameters.md");
  const std::size_t table = page.find("| name | default |");
  ASSERT_NE(table, std::string::npos);
  EXPECT_EQ(page.substr(table), r.out) << "regenerate the table with: onering params --markdown";
}

}  // namespace
}  // namespace onering
