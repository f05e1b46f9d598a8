// `onering reconstruct` and `onering bench reconstruct`, run as a user runs them: the mesh, the
// sphere and the report are written (double precision kept, every point a vertex, closed),
// every mesh format works, refused and bad input exit 1 with one line and leave no file.

#include "cli_run.hpp"
#include "test_support.hpp"

#include "onering/core/io/mesh_io.hpp"
#include "onering/core/io/point_io.hpp"
#include "onering/core/mesh.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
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

// Points as x y z text with every digit of the doubles.
void write_xyz(const std::filesystem::path& file, const std::vector<Eigen::Vector3d>& pts) {
  std::string text;
  char line[128];
  for (const Eigen::Vector3d& p : pts) {
    std::snprintf(line, sizeof line, "%.17g %.17g %.17g\n", p.x(), p.y(), p.z());
    text += line;
  }
  test::write_file(file, text);
}

// An off-centre sphere of radius 2, so that the coordinates need double precision to round-trip.
std::vector<Eigen::Vector3d> sphere_cloud(std::size_t n, std::uint64_t seed) {
  std::vector<Eigen::Vector3d> p = test::sphere_points(n, 2.0, seed);
  for (Eigen::Vector3d& q : p) q += Eigen::Vector3d(1000.123456789, -20.5, 3.25);
  return p;
}

TEST(ReconstructCli, WritesAClosedMeshItsSphereAndAReport) {
  test::TempDir dir;
  const std::vector<Eigen::Vector3d> pts = sphere_cloud(3000, 1);
  write_xyz(dir / "in.xyz", pts);
  const test::CliRun r = run("reconstruct " + (dir / "in.xyz").string() + " -o " + (dir / "out.ply").string() +
                             " --sphere " + (dir / "sphere.ply").string() + " --report " + (dir / "r.json").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("Euler characteristic 2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("closed 2-manifold"), std::string::npos) << r.out;
  const TriangleSoup mesh = io::read_mesh(dir / "out.ply");
  ASSERT_EQ(mesh.positions.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) ASSERT_EQ(mesh.positions[i], pts[i]) << i;  // input order, every digit
  EXPECT_EQ(mesh.faces.size(), 2 * pts.size() - 4);
  const SoupTopology t = soup_topology(mesh);
  EXPECT_EQ(t.boundary_edges + t.non_manifold_edges + t.inconsistent_edges + t.non_manifold_vertices +
                t.unreferenced_vertices,
            0u);
  EXPECT_NE(test::read_file(dir / "out.ply").find("property float nx"), std::string::npos);
  const io::ReadResult sphere = io::read_points(dir / "sphere.ply");
  ASSERT_EQ(sphere.points.size(), pts.size());
  for (const Eigen::Vector3d& x : sphere.points.positions) EXPECT_NEAR(x.norm(), 1.0, 1e-9);
  const std::string json = test::read_file(dir / "r.json");
  for (const char* key : {"\"vertices\": 3000", "\"euler_characteristic\": 2", "\"boundary_edges\": 0",
                          "\"non_manifold_edges\": 0", "\"faces_against_analysis_normals\"", "\"edge_length_over_spacing\"",
                          "\"seconds\"", "\"analysis_s\"", "\"orientation\": {\"components\": 1,",
                          "\"turned_outward\"", "\"visibility_turned\"", "\"unoriented\""})
    EXPECT_NE(json.find(key), std::string::npos) << key << "\n" << json;
}

TEST(ReconstructCli, EveryMeshFormat) {
  test::TempDir dir;
  write_xyz(dir / "in.xyz", sphere_cloud(1500, 2));
  for (const char* ext : {".off", ".obj", ".stl", ".ply"}) {
    const std::string out = (dir / (std::string("out") + ext)).string();
    const test::CliRun r = run("reconstruct -q " + (dir / "in.xyz").string() + " -o " + out);
    ASSERT_EQ(r.code, 0) << ext << ": " << r.out;
    EXPECT_TRUE(std::filesystem::file_size(out) > 0) << ext;
    if (std::string(ext) != ".stl") {
      EXPECT_EQ(io::read_mesh(out).faces.size(), 2 * 1500u - 4) << ext;
    }
  }
}

TEST(ReconstructCli, RefusesTwoSurfacesWithOneLineAndWritesNothing) {
  test::TempDir dir;
  std::vector<Eigen::Vector3d> pts = sphere_cloud(2000, 3);
  for (const Eigen::Vector3d& q : sphere_cloud(2000, 4)) pts.push_back(q + Eigen::Vector3d(10, 0, 0));
  write_xyz(dir / "in.xyz", pts);
  const test::CliRun r = run("reconstruct -q " + (dir / "in.xyz").string() + " -o " + (dir / "out.ply").string() +
                             " --sphere " + (dir / "s.ply").string() + " --report " + (dir / "r.json").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_NE(r.out.find("cannot reconstruct"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("onering repair"), std::string::npos) << r.out;
  EXPECT_EQ(dir.files(), std::vector<std::string>{"in.xyz"});
}

// The bundled kitten scan has genus 1 (by `onering repair`). The handle test of step 0 misses its
// handle at 5 210 points, and the disks then meet in a band that is not connected. That refusal
// must name the case and point to repair too.
TEST(ReconstructCli, RefusesTheKittensHandleWithOneLinePointingToRepair) {
  test::TempDir dir;
  const std::string kitten = std::string(ONERING_DATA_DIR) + "/kitten.xyz";
  const test::CliRun r = run("reconstruct -q " + kitten + " -o " + (dir / "out.ply").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_NE(r.out.find("cannot reconstruct"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("onering repair"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("not connected"), std::string::npos) << r.out;  // step 2's refusal, not step 0's
  EXPECT_NE(r.out.find("kitten.xyz"), std::string::npos) << r.out;
  EXPECT_TRUE(dir.files().empty());
}

TEST(ReconstructCli, BadOutputNameIsRefusedBeforeTheWork) {
  test::TempDir dir;
  write_xyz(dir / "in.xyz", sphere_cloud(500, 5));
  test::CliRun r = run("reconstruct -q " + (dir / "in.xyz").string() + " -o " + (dir / "out.xyz").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("out.xyz"), std::string::npos) << r.out;
  r = run("reconstruct -q " + (dir / "in.xyz").string() + " -o " + (dir / "out.ply").string() + " --sphere " +
          (dir / "s.off").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_EQ(dir.files(), std::vector<std::string>{"in.xyz"});
  r = run("reconstruct -q " + (dir / "missing.xyz").string() + " -o " + (dir / "out.ply").string());
  EXPECT_EQ(r.code, 1) << r.out;
  r = run("reconstruct " + (dir / "in.xyz").string());  // no -o
  EXPECT_EQ(r.code, 2) << r.out;
}

TEST(BenchReconstructCli, ScoresTimesAndReportsClaims) {
  test::TempDir dir;
  const test::CliRun r = run("bench reconstruct " + std::string(ONERING_DATA_DIR) +
                             "/ellipsoid.off --n 3000 --points 2000 3000 --samples 20000 --no-open3d -q --out " +
                             (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("claims:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("PASS claim (ellipsoid.closed)"), std::string::npos) << r.out;
  std::ifstream q(dir / "out" / "quality.csv"), t(dir / "out" / "timing.csv");
  std::vector<std::string> ql, tl;
  for (std::string line; std::getline(q, line);) ql.push_back(line);
  for (std::string line; std::getline(t, line);) tl.push_back(line);
  ASSERT_EQ(ql.size(), 1u + 1u + 2u);  // comment, header, two sizes
  EXPECT_EQ(test::csv_fields(ql[1])[0], "mesh");
  ASSERT_EQ(tl.size(), 1u + 2u);
  EXPECT_EQ(test::csv_fields(tl[0]).size(), 16u);
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "claims.csv"));
}

#ifdef ONERING_TEST_WITH_REPAIR
// `repair` on the same kind of cloud: a watertight genus-0 mesh, and a report that says so and
// how the orientation went (one component, nothing flagged on a clean sphere).
TEST(RepairCli, WritesAWatertightMeshAndAReportWithTheOrientation) {
  test::TempDir dir;
  write_xyz(dir / "in.xyz", sphere_cloud(3000, 6));
  const test::CliRun r = run("repair " + (dir / "in.xyz").string() + " -o " + (dir / "out.off").string() + " --report " +
                             (dir / "r.json").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const TriangleSoup mesh = io::read_mesh(dir / "out.off");
  const SoupTopology t = soup_topology(mesh);
  EXPECT_GT(mesh.faces.size(), 0u);
  EXPECT_EQ(t.boundary_edges + t.non_manifold_edges + t.inconsistent_edges, 0u);
  const std::string json = test::read_file(dir / "r.json");
  for (const char* key : {"\"watertight\": true", "\"genus\": 0", "\"outward\": true",
                          "\"orientation\": {\"components\": 1,", "\"unoriented\": 0,"})
    EXPECT_NE(json.find(key), std::string::npos) << key << "\n" << json;
}
#endif

}  // namespace
}  // namespace onering
