// `onering generate` and `onering bench synthetic --quick`, run as a user runs them: the files they
// write exist and parse, the claims are all reported, --strict's exit code follows them. No time
// is asserted.

#include "onering/core/io/point_io.hpp"

#include "cli_run.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#ifndef ONERING_CLI
#error "ONERING_CLI must name the onering executable"
#endif

namespace onering {
namespace {

using test::CliRun;
using test::csv_fields;

CliRun run(const std::string& args) { return test::run_cli(ONERING_CLI, args); }

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  [[nodiscard]] std::size_t column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    return header.size();
  }
};

// Parses a CSV file: '#' comment lines, a header, rows with as many fields as the header.
Table read_csv(const std::filesystem::path& file) {
  Table t;
  std::istringstream in(test::read_file(file));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (t.header.empty()) {
      t.header = csv_fields(line);
      continue;
    }
    t.rows.push_back(csv_fields(line));
    EXPECT_EQ(t.rows.back().size(), t.header.size()) << file << ": " << line;
  }
  return t;
}

bool is_number(const std::string& s) {
  if (s.empty()) return false;
  char* end = nullptr;
  (void)std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

// The CSV files: each with a header and rows of as many fields, and the columns the docs name.
void check_csv_files(const std::filesystem::path& out, const CliRun& result) {
  const struct {
    const char* file;
    std::vector<std::string> columns;
  } expected[] = {
      {"samples.csv", {"shape", "pattern", "position", "tangential", "normal", "method", "abs_dot", "ring_size"}},
      {"fig6_interior.csv", {"method", "shape", "noise", "level", "mean", "sd", "count"}},
      {"fig7_boundary.csv", {"method", "shape", "noise", "level", "mean", "sd", "count"}},
      {"confusion_interior.csv", {"truth", "flat", "ridge", "bowl", "saddle", "edge", "corner", "boundary"}},
      {"confusion_boundary.csv", {"truth", "flat", "ridge", "bowl", "saddle", "edge", "corner", "boundary"}},
      {"exhaustive.csv", {"shape", "pattern", "optimum", "heuristic", "abs_gap", "rel_gap"}},
      {"timings.csv", {"stage", "mean_ms", "sd_ms", "paper_mean_ms"}},
      {"claims.csv", {"id", "status", "claim", "figures"}},
  };
  for (const auto& e : expected) {
    const std::filesystem::path f = out / e.file;
    ASSERT_TRUE(std::filesystem::is_regular_file(f)) << e.file << "\n" << result.out;
    const Table t = read_csv(f);
    EXPECT_FALSE(t.rows.empty()) << e.file;
    for (const std::string& c : e.columns) EXPECT_LT(t.column(c), t.header.size()) << e.file << ": " << c;
  }
  // Spot checks of content: 4 methods per sample, 6 shapes per confusion matrix, numbers where
  // numbers belong.
  const Table samples = read_csv(out / "samples.csv");
  EXPECT_EQ(samples.rows.size() % 4, 0u);
  for (const auto& r : samples.rows) ASSERT_TRUE(is_number(r[samples.column("abs_dot")])) << r[0];
  EXPECT_EQ(read_csv(out / "confusion_interior.csv").rows.size(), 6u);
  const Table fig6 = read_csv(out / "fig6_interior.csv");
  EXPECT_EQ(fig6.rows.size(), 4u * 2u * 6u * 3u);  // methods x noise kinds x shapes x quick levels
  for (const auto& r : fig6.rows) EXPECT_TRUE(is_number(r[fig6.column("mean")]) && is_number(r[fig6.column("sd")]));
  const Table timings = read_csv(out / "timings.csv");
  EXPECT_EQ(timings.rows.front()[0], "total");
  EXPECT_NE(test::read_file(out / "timings.csv").find("# table 2"), std::string::npos);  // the machine header
  const Table ex = read_csv(out / "exhaustive.csv");
  EXPECT_GE(ex.rows.size(), 30u);
  for (const auto& r : ex.rows) EXPECT_TRUE(is_number(r[ex.column("rel_gap")]));
}

// fig6.png and fig7.png start with the PNG signature (when matplotlib is there).
void check_plots(const std::filesystem::path& out, const CliRun& result) {
#ifdef ONERING_HAVE_MATPLOTLIB
  for (const char* png : {"fig6.png", "fig7.png"}) {
    const std::filesystem::path f = out / png;
    ASSERT_TRUE(std::filesystem::is_regular_file(f)) << png << "\n" << result.out;
    const std::string bytes = test::read_file(f);
    ASSERT_GE(bytes.size(), 8u);
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << png;
  }
#else
  // Without matplotlib the bench names the command that would draw them.
  (void)out;
  EXPECT_NE(result.out.find("plot_synthetic.py"), std::string::npos) << result.out;
#endif
}

// Every claim printed once as PASS or FAIL; --strict exits 1 exactly when one fails.
void check_claims(const std::filesystem::path& out, const CliRun& result) {
  bool any_fail = false;
  for (const char* id : {"a", "b", "c", "d", "e", "f", "g", "h"}) {
    const std::string pass = std::string("PASS claim (") + id + ")", fail = std::string("FAIL claim (") + id + ")";
    const bool p = result.out.find(pass) != std::string::npos, f = result.out.find(fail) != std::string::npos;
    EXPECT_TRUE(p != f) << id << "\n" << result.out;
    any_fail = any_fail || f;
  }
  EXPECT_EQ(result.code, any_fail ? 1 : 0) << result.out;
  EXPECT_NE(result.out.find("total time"), std::string::npos);
  const Table claims = read_csv(out / "claims.csv");
  EXPECT_EQ(claims.rows.size(), 8u);
  for (const auto& r : claims.rows) EXPECT_TRUE(r[1] == "PASS" || r[1] == "FAIL") << r[0];
}

TEST(BenchSynthetic, QuickRunWritesEveryFileAndReportsEveryClaim) {
  // One run (it takes a while), three groups of checks.
  test::TempDir dir;
  const std::filesystem::path out = dir / "out";
  const CliRun result = run("bench synthetic --quick --strict -q --threads 2 --out " + out.string());
  {
    SCOPED_TRACE("csv files");
    check_csv_files(out, result);
  }
  {
    SCOPED_TRACE("plots");
    check_plots(out, result);
  }
  {
    SCOPED_TRACE("claims");
    check_claims(out, result);
  }
}

TEST(Generate, WritesTheWholeSampleWithTruthAndTheCentreFlag) {
  test::TempDir dir;
  struct Case {
    std::string args;
    std::size_t vertices;
  };
  const std::vector<Case> cases = {
      {"flat grid", 25},
      {"sphere contours --tangential-noise 0.5", 30},  // the contour pattern: 10 x 3
      {"corner hex --neighbours 12 --boundary --normal-noise 1", 13},
      {"saddle random --neighbours 40 --seed 9 --spacing 0.01", 41},
  };
  for (const Case& c : cases) {
    const std::filesystem::path f = dir / "sample.ply";
    const CliRun r = run("generate " + c.args + " -o " + f.string() + " --ascii");
    ASSERT_EQ(r.code, 0) << c.args << "\n" << r.out;
    const io::ReadResult in = io::read_points(f);
    EXPECT_EQ(in.points.size(), c.vertices) << c.args;
    EXPECT_TRUE(in.points.has_normals()) << c.args;
    // ascii body: x y z nx ny nz shape is_centre, exactly one centre
    const std::string text = test::read_file(f);
    EXPECT_NE(text.find("property int shape"), std::string::npos);
    EXPECT_NE(text.find("property int is_centre"), std::string::npos);
    std::istringstream body(text.substr(text.find("end_header\n") + 11));
    std::string line;
    std::size_t rows = 0, centres = 0;
    while (std::getline(body, line)) {
      std::istringstream fields(line);
      double v[6];
      int shape = -1, centre = -1;
      for (double& x : v) fields >> x;
      fields >> shape >> centre;
      ASSERT_TRUE(fields) << line;
      EXPECT_GE(shape, 0);
      EXPECT_LE(shape, 6);
      centres += centre == 1;
      ++rows;
    }
    EXPECT_EQ(rows, c.vertices);
    EXPECT_EQ(centres, 1u) << c.args;
  }
}

TEST(Generate, RejectsUnknownShapesAndImpossibleParametersAsUsageErrors) {
  test::TempDir dir;
  const std::string out = " -o " + (dir / "x.ply").string();
  EXPECT_EQ(run("generate blob grid" + out).code, 2);
  EXPECT_EQ(run("generate flat squares" + out).code, 2);
  EXPECT_EQ(run("generate flat grid").code, 2);  // no output
  const CliRun wrap = run("generate cylinder hex --curvature 5" + out);
  EXPECT_EQ(wrap.code, 2);
  EXPECT_NE(wrap.out.find("wraps"), std::string::npos) << wrap.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.ply"));
}

}  // namespace
}  // namespace onering
