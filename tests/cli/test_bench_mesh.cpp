// `onering bench mesh` and `onering bench noise`, run as a user runs them on a bundled mesh at a
// small size: the CSV files exist and parse with the documented columns, every claim is reported,
// --strict's exit code follows the claims, bad input and usage errors exit 1 and 2. No time or
// accuracy is asserted here (tests/analysis/test_bench_claims.cpp asserts the accuracy claim).

#include "cli_run.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#ifndef ONERING_CLI
#error "ONERING_CLI must name the onering executable"
#endif
#ifndef ONERING_DATA_DIR
#error "ONERING_DATA_DIR must name the project's data/ folder"
#endif

namespace onering {
namespace {

using CliResult = test::CliRun;

CliResult run(const std::string& args) { return test::run_cli(ONERING_CLI, args); }

// Rows of a CSV file as fields.
std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& file) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) rows.push_back(test::csv_fields(line));
  return rows;
}

const std::string kSphere = std::string(ONERING_DATA_DIR) + "/sphere.off";

double number(const std::string& s) {
  std::size_t used = 0;
  const double v = std::stod(s, &used);
  EXPECT_EQ(used, s.size()) << s;
  return v;
}

TEST(BenchMeshCli, WritesTable1ByClassAndClaims) {
  test::TempDir dir;
  const CliResult r =
      run("bench mesh " + kSphere + " --n 3000 --variants vertices,uniform,contour --no-features -q --out " +
          (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("claims:"), std::string::npos) << r.out;
  const auto table = read_csv(dir / "out" / "table1.csv");
  ASSERT_EQ(table.size(), 1u + 3 * 5) << "header + 3 variants x 5 methods";
  ASSERT_EQ(table[0].size(), 16u);
  EXPECT_EQ(table[0][0], "mesh");
  EXPECT_EQ(table[0][9], "pct_lt_0.99");
  EXPECT_EQ(table[0][10], "rms_deg");
  for (std::size_t i = 1; i < table.size(); ++i) {
    ASSERT_EQ(table[i].size(), 16u);
    EXPECT_EQ(table[i][0], "sphere");
    const double mean = number(table[i][5]), rms = number(table[i][10]);
    EXPECT_GE(mean, 0.0);
    EXPECT_LE(mean, 1.0);
    EXPECT_GE(rms, 0.0);
  }
  EXPECT_EQ(table[1][1], "vertices");
  EXPECT_EQ(table[1][2], "162");
  EXPECT_EQ(table[1][3], "ours");
  const auto by_class = read_csv(dir / "out" / "by_class.csv");
  ASSERT_GT(by_class.size(), 1u);
  EXPECT_EQ(by_class[0][2], "classes_from");
  for (std::size_t i = 1; i < by_class.size(); ++i) ASSERT_EQ(by_class[i].size(), 16u);
  const auto claims = read_csv(dir / "out" / "claims.csv");
  ASSERT_GT(claims.size(), 1u);
  bool any_fail = false;
  for (std::size_t i = 1; i < claims.size(); ++i) {
    ASSERT_EQ(claims[i].size(), 4u);
    EXPECT_TRUE(claims[i][1] == "PASS" || claims[i][1] == "FAIL" || claims[i][1] == "SKIP") << claims[i][1];
    any_fail = any_fail || claims[i][1] == "FAIL";
    EXPECT_NE(r.out.find(claims[i][1] + " claim (" + claims[i][0] + "):"), std::string::npos) << claims[i][0];
  }
  bool contour_claim = false;
  for (const auto& c : claims) contour_claim = contour_claim || c[0] == "rms-vs-svd/contour";
  EXPECT_TRUE(contour_claim);
  const CliResult strict = run("bench mesh " + kSphere +
                               " --n 3000 --variants vertices,uniform,contour --no-features -q "
                               "--strict --out " +
                               (dir / "strict").string());
  EXPECT_EQ(strict.code, any_fail ? 1 : 0) << strict.out;
}

TEST(BenchMeshCli, WritesCasesInTheRefereesLayout) {
  test::TempDir dir;
  const CliResult r = run("bench mesh " + kSphere + " --variants vertices --no-features -q --write-cases --out " +
                          (dir / "c").string());
  ASSERT_EQ(r.code, 0) << r.out;
  auto lines = [](const std::filesystem::path& f) {
    std::ifstream in(f);
    std::vector<std::vector<double>> rows;
    for (std::string line; std::getline(in, line);) {
      std::istringstream w(line);
      std::vector<double> v;
      for (double x; w >> x;) v.push_back(x);
      rows.push_back(v);
    }
    return rows;
  };
  const auto xyz = lines(dir / "c" / "sphere_vertices.xyz");
  const auto nrm = lines(dir / "c" / "sphere_vertices.normals");
  const auto idx = lines(dir / "c" / "sphere_vertices.eval_idx");
  ASSERT_EQ(xyz.size(), 162u);
  ASSERT_EQ(nrm.size(), 162u);
  ASSERT_EQ(idx.size(), 162u);  // fewer than 5000 points: all are scored
  for (std::size_t i = 0; i < xyz.size(); ++i) {
    ASSERT_EQ(xyz[i].size(), 3u);
    ASSERT_EQ(nrm[i].size(), 3u);
    EXPECT_NEAR(std::sqrt(nrm[i][0] * nrm[i][0] + nrm[i][1] * nrm[i][1] + nrm[i][2] * nrm[i][2]), 1.0, 1e-12);
    EXPECT_EQ(idx[i][0], static_cast<double>(i));
  }
}

TEST(BenchMeshCli, RejectsBadInputAndUsage) {
  test::TempDir dir;
  const CliResult missing = run("bench mesh " + (dir / "none.off").string() + " -q --out " + (dir / "o").string());
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.out.find((dir / "none.off").string() + ": cannot open file"), std::string::npos) << missing.out;
  const CliResult variant = run("bench mesh " + kSphere + " --variants uniform,bogus -q --out " + (dir / "o").string());
  EXPECT_EQ(variant.code, 2);
  EXPECT_NE(variant.out.find("unknown variant 'bogus'"), std::string::npos) << variant.out;
  EXPECT_EQ(run("bench mesh " + kSphere + " --set nonsense=1 -q --out " + (dir / "o").string()).code, 2);
  EXPECT_EQ(run("bench noise").code, 2);
}

TEST(BenchNoiseCli, WritesTheSweepAndModelError) {
  test::TempDir dir;
#ifdef ONERING_HAVE_MATPLOTLIB
  const std::string plot;
#else
  const std::string plot = " --no-plot";
#endif
  const CliResult r = run("bench noise " + kSphere + " --steps 2 -q --out " + (dir / "n").string() + plot);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto noise = read_csv(dir / "n" / "noise.csv");
  ASSERT_EQ(noise.size(), 1u + 3 * 5 * 3) << "header + 3 steps x 5 methods x (all, flat, not flat)";
  EXPECT_EQ(noise[0][5], "group");
  for (std::size_t i = 1; i < noise.size(); ++i) ASSERT_EQ(noise[i].size(), noise[0].size());
  const auto model = read_csv(dir / "n" / "model_error.csv");
  ASSERT_EQ(model.size(), 4u);
  EXPECT_EQ(model[2][6], "0.035");  // step 1 next to the paper's first value
  EXPECT_GE(number(model[1][3]), 0.0);
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "n" / "claims.csv"));
#ifdef ONERING_HAVE_MATPLOTLIB
  EXPECT_GT(std::filesystem::file_size(dir / "n" / "noise.png"), 1000u);
#endif
}

}  // namespace
}  // namespace onering
