// `onering bench orient`, run as a user runs it on a bundled mesh (fandisk) at a small size, without the
// referee: the table and the claims are written, and so are each variant's points and their true
// outward normals. Those files are checked against the bench's own count: `onering orient` on the
// written points, scored here against the written truth, must find the same points inward and
// unoriented as orient.csv says. No accuracy or time is asserted (the bench's claims do that).

#include "cli_run.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>

#include <cmath>
#include <cstddef>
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

test::CliRun run(const std::string& args) { return test::run_cli(ONERING_CLI, args); }

std::vector<Eigen::Vector3d> read_triples(const std::filesystem::path& file) {
  std::vector<Eigen::Vector3d> v;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    std::istringstream s(line);
    Eigen::Vector3d p;
    s >> p.x() >> p.y() >> p.z();
    EXPECT_FALSE(s.fail()) << file << ": " << line;
    v.push_back(p);
  }
  return v;
}

// An ASCII PLY of `onering orient`: each vertex's normal and its `oriented` flag.
struct Oriented {
  std::vector<Eigen::Vector3d> normals;
  std::vector<int> oriented;
};

Oriented read_oriented_ply(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<std::string> props;
  std::size_t count = 0;
  for (std::string line; std::getline(in, line) && line != "end_header";) {
    std::istringstream s(line);
    std::string word, type, name;
    s >> word;
    if (word == "element") s >> type >> count;
    if (word == "property") {
      s >> type >> name;
      props.push_back(name);
    }
  }
  auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < props.size(); ++i)
      if (props[i] == name) return i;
    ADD_FAILURE() << file << " has no property " << name;
    return std::size_t{0};
  };
  const std::size_t nx = column("nx"), ny = column("ny"), nz = column("nz"), flag = column("oriented");
  Oriented o;
  std::vector<double> row(props.size());
  for (std::size_t v = 0; v < count; ++v) {
    for (double& x : row) in >> x;
    o.normals.emplace_back(row[nx], row[ny], row[nz]);
    o.oriented.push_back(static_cast<int>(row[flag]));
  }
  EXPECT_FALSE(in.fail()) << file;
  return o;
}

TEST(BenchOrientCli, WritesThePointsAndATruthThatScoresAsTheBenchDoes) {
  test::TempDir dir;
  const std::filesystem::path out = dir / "out";
  const test::CliRun r = run("bench orient " + std::string(ONERING_DATA_DIR) +
                             "/fandisk.off --n 3000 --variants contour,noise_med --peers " + (dir / "no-peers").string() +
                             " -q --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("claims:"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::is_regular_file(out / "claims.csv"));
  std::ifstream csv(out / "orient.csv");
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  EXPECT_EQ(line, "mesh,variant,points,method,outward_share,inward,unoriented,largest_wrong_share,orient_seconds");
  std::size_t rows = 0, wrong = 0;
  while (std::getline(csv, line)) {
    const std::vector<std::string> f = test::csv_fields(line);
    ASSERT_EQ(f.size(), 9u) << line;
    EXPECT_EQ(f[3], "ours") << "no referee: ours alone";
    ++rows;
    const std::string stem = (out / ("fandisk_" + f[1])).string();
    const std::vector<Eigen::Vector3d> points = read_triples(stem + ".xyz");
    const std::vector<Eigen::Vector3d> truth = read_triples(stem + ".truth");
    ASSERT_EQ(points.size(), std::stoul(f[2])) << line;
    ASSERT_EQ(truth.size(), points.size());
    for (const Eigen::Vector3d& t : truth) ASSERT_NEAR(t.norm(), 1.0, 1e-9);

    const std::string oriented = (dir / ("o_" + f[1] + ".ply")).string();
    const test::CliRun o = run("orient " + stem + ".xyz -o " + oriented + " --ascii -q");
    ASSERT_EQ(o.code, 0) << o.out;
    const Oriented ours = read_oriented_ply(oriented);
    ASSERT_EQ(ours.normals.size(), points.size());
    std::size_t inward = 0, unoriented = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (ours.oriented[i] == 0)
        ++unoriented;
      else if (ours.normals[i].dot(truth[i]) <= 0)
        ++inward;
    }
    EXPECT_EQ(std::to_string(inward), f[5]) << f[1] << ": the bench's inward count";
    EXPECT_EQ(std::to_string(unoriented), f[6]) << f[1] << ": the bench's unoriented count";
    wrong += inward + unoriented;
  }
  EXPECT_EQ(rows, 2u);
  // Fandisk's creases and noise leave a few points wrong, so the counts compared are not all 0
  // (measured: 9 inward on the contour slices, 24 inward and 2 unoriented at noise_med).
  EXPECT_GT(wrong, 0u);
}

}  // namespace
}  // namespace onering
