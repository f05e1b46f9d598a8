// The issue's acceptance claim for the real-data comparison (section 7.2): "on every mesh bundled
// in data/, ours has a lower RMS angle error than SVD on the contour and gradient variants", with
// table 1's protocol (SVD with one round of normal-based re-weighting, default parameters for
// ours), at N = 20 000 points instead of the bench's 100 000 so that the test takes seconds.
//
// The claim does not hold for the contour variant of the two CAD meshes (measured at N = 20 000:
// cube-meshed 4.18 vs 1.95 degrees, fandisk 11.59 vs 10.88; the outliers are contour points next
// to a sharp edge, which the re-weighted plane fit smooths across). As issue 5 asks, that part is
// not asserted here but stays visible: the test prints it, `onering bench mesh` reports it as
// FAIL and docs/evaluation.md lists it with its figures. Everything else is asserted.

#include "onering/evaluation/estimators.hpp"
#include "onering/evaluation/mesh_cases.hpp"
#include "onering/evaluation/normal_metrics.hpp"
#include "onering/evaluation/reference_surface.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#ifndef ONERING_DATA_DIR
#error "ONERING_DATA_DIR must name the project's data/ folder"
#endif

namespace onering::evaluation {
namespace {

std::vector<std::filesystem::path> bundled_meshes() {
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::directory_iterator(ONERING_DATA_DIR)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file() && (ext == ".off" || ext == ".ply" || ext == ".obj")) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(BenchClaims, DataHoldsTheBundledMeshes) {
  const auto meshes = bundled_meshes();
  for (const char* name : {"sphere.off", "ellipsoid.off", "cube-meshed.off"})
    EXPECT_NE(std::find(meshes.begin(), meshes.end(), std::filesystem::path(ONERING_DATA_DIR) / name), meshes.end())
        << name;
}

bool claim_known_to_fail(const std::filesystem::path& mesh, MeshVariant v) {
  const std::string name = mesh.filename().string();
  return v == MeshVariant::Contour && (name == "cube-meshed.off" || name == "fandisk.off");
}

TEST(BenchClaims, OursHasALowerRmsErrorThanSvdOnContourAndGradientOfEveryBundledMesh) {
  const std::vector<Estimator> all = table1_estimators(AnalysisParams{}, false);
  const Estimator& ours = all[0];
  const Estimator& svd = *std::find_if(all.begin(), all.end(), [](const Estimator& e) { return e.name == "svd_rw1"; });
  ASSERT_EQ(ours.name, "ours");
  ASSERT_EQ(svd.baseline.reweight_rounds, 1);
  MeshCaseParams p;
  p.n = 20000;
  for (const auto& file : bundled_meshes()) {
    const ReferenceSurface mesh = read_reference_surface(file);
    for (const MeshVariant v : {MeshVariant::Contour, MeshVariant::Gradient}) {
      const MeshCase c = make_mesh_case(mesh, v, p);
      const KnnIndex index(c.points.positions);
      const KnnTable knn = compute_knn(index, svd.baseline.k);
      const NormalMetrics o = normal_metrics(run_estimator(ours, c.points, knn).normals, c.truth, c.eval_indices);
      const NormalMetrics s = normal_metrics(run_estimator(svd, c.points, knn).normals, c.truth, c.eval_indices);
      std::printf("%s %s: ours %.2f deg, SVD+1 %.2f deg (%zu points)%s\n", file.filename().string().c_str(),
                  std::string(variant_name(v)).c_str(), o.rms_deg, s.rms_deg, c.points.size(),
                  claim_known_to_fail(file, v) ? " [known FAIL, not asserted; docs/evaluation.md]" : "");
      if (claim_known_to_fail(file, v)) continue;
      EXPECT_LT(o.rms_deg, s.rms_deg) << file.filename().string() << " " << variant_name(v) << ": ours " << o.rms_deg
                                      << " deg, SVD+1 " << s.rms_deg << " deg (" << c.points.size() << " points)";
    }
  }
}

}  // namespace
}  // namespace onering::evaluation
