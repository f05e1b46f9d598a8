// After the retries of section 6.1 (not in the paper): a smooth or boundary result whose model
// score is still above retry_score is a misfit the retries could not resolve. On the half disk of
// a curved boundary the search can close the ring by tilting the projection 50-60 degrees (the
// far samples bend below the boundary row and appear on its other side): that ring has no gap
// and a low e_p, and its models score 0.4. A jet over d and Q sees the half disk as it is. Its
// normal is taken only where the tilt is what happened (Q leaves a gap around d at the jet's
// normal and none at the result's), where the jet is well posed (two contour slices are not: its
// design matrix is singular there), and where the smooth models themselves score far better at
// the jet's normal (docs/decisions.md, "Misfits the retries leave").

#include "search_state.hpp"

#include "local_fit.hpp"

#include "onering/analysis/local_frame.hpp"

#include <algorithm>
#include <numbers>
#include <vector>

namespace onering::method {

namespace {

// The widest angle around d, in the projection, that no point of q falls in.
double largest_gap_around_d(const TangentProjection& proj, const Neighbourhood& q, std::vector<double>& angles) {
  angles.clear();
  for (std::size_t j = 0; j < q.size(); ++j)
    if (!proj.at_origin(j, q)) angles.push_back(proj.angle[j]);
  if (angles.size() < 2) return 2 * std::numbers::pi;
  std::sort(angles.begin(), angles.end());
  double gap = angles.front() + 2 * std::numbers::pi - angles.back();
  for (std::size_t j = 1; j < angles.size(); ++j) gap = std::max(gap, angles[j] - angles[j - 1]);
  return gap;
}

}  // namespace

void fall_back_on_misfit(SearchState& s, const Eigen::Vector3d& d, std::size_t k, std::size_t shape_k, PointResult& r) {
  const AnalysisParams& p = s.params;
  if (!(p.misfit_jet_ratio > 0) || r.status != PointStatus::Ok) return;
  if (!(is_smooth(r.shape) || r.shape == ShapeClass::Boundary) || !(r.noise_score > p.retry_score)) return;
  const std::size_t m = std::min(std::max(k, shape_k), s.kept.size());
  s.jet_points.clear();
  s.jet_points.push_back(d);
  s.jet_points.insert(s.jet_points.end(), s.kept.begin(), s.kept.begin() + static_cast<std::ptrdiff_t>(m));
  const JetFit jet = fit_jet(s.jet_points, p.noise_fit_weighted, true);
  if (!jet.ok || !(jet.conditioning >= p.misfit_jet_conditioning)) return;
  s.proj.project(s.ring_nb, jet.normal);
  if (!(largest_gap_around_d(s.proj, s.ring_nb, s.jet_angles) > p.boundary_wedge_angle)) return;
  s.proj.project(s.ring_nb, r.normal);
  if (largest_gap_around_d(s.proj, s.ring_nb, s.jet_angles) > p.boundary_wedge_angle) return;
  const ShapeFit fit = fit_shape_models(s.shape_nb, jet.normal, p);
  if (!(fit.best_score() < p.misfit_jet_ratio * r.noise_score)) return;
  r.normal = on_side_of(jet.normal, r.normal);
  if (!is_smooth(r.shape)) return;  // a boundary stays one: its score is the flat model's
  r.shape = static_cast<ShapeClass>(fit.best);
  r.noise_score = fit.best_score();
  r.feature_size = fit.feature_size();
}

}  // namespace onering::method
