// Figure 2 for one point: the neighbourhoods, the three starting normals, one search (initial
// pairs, ring optimisation, feature search), the final choice, and section 6.1's retries.

#include "search_state.hpp"

#include "onering/analysis/local_frame.hpp"

#include <algorithm>
#include <numbers>

namespace onering::method {

namespace {

// 12 directions evenly spread on the sphere (section 6.1): the vertices of an icosahedron.
std::vector<Eigen::Vector3d> icosahedron() {
  const double g = (1 + std::sqrt(5.0)) / 2;
  std::vector<Eigen::Vector3d> v;
  for (double a : {-1.0, 1.0})
    for (double b : {-g, g}) {
      v.emplace_back(0, a, b);
      v.emplace_back(a, b, 0);
      v.emplace_back(b, 0, a);
    }
  for (auto& x : v) x.normalize();
  return v;
}

}  // namespace

SearchState::SearchState(const AnalysisParams& p) : params(p) {
  const auto kmax = static_cast<std::size_t>(p.max_neighbours());
  kept.reserve(kmax);
  ring.reserve(kmax);
  trial.reserve(kmax);
  scratch.reserve(std::max<std::size_t>(kmax, static_cast<std::size_t>(p.wedges)));
  delta.reserve(kmax);
  jet_points.reserve(kmax + 1);
  jet_angles.reserve(kmax);
  member.reserve(kmax);
  by_angle.reserve(kmax);
  best.ring.reserve(kmax);
  best_smooth.ring.reserve(kmax);
  feature_start.ring.reserve(kmax);
  fits.reserve(64);
  boundaries = has_feature(p.features, Features::Boundaries);
  edges = has_feature(p.features, Features::Edges);
  corners = has_feature(p.features, Features::Corners);
  features.reserve(kMaxFeatures);
  seeds.reserve(4 * kMaxSeedsPerRing);
  if (boundaries) {
    sphere_dirs = icosahedron();
    sphere_dirs.resize(std::min<std::size_t>(sphere_dirs.size(), static_cast<std::size_t>(p.sphere_directions)));
  }
  initial.resize(3 + sphere_dirs.size());
  for (Candidate& c : initial) c.ring.reserve(kmax);
}

void set_neighbourhoods(SearchState& s, const Eigen::Vector3d& d, std::size_t k, std::size_t shape_k) {
  s.ring_nb.assign(d, std::span(s.kept).first(std::min(k, s.kept.size())), s.params);
  s.shape_nb.assign(d, std::span(s.kept).first(std::min(shape_k, s.kept.size())), s.params);
}

bool search_once(SearchState& s, const std::array<Eigen::Vector3d, 3>& starts) {
  s.initial_count = 0;
  s.fits.clear();
  s.features.clear();
  s.mask = kAllSmoothModels;
  s.have_best = s.have_smooth = false;
  s.fixed_feature = -1;
  find_initial_pairs(s, starts, false);
  // Section 6.1: when every smooth candidate of the three starts is a boundary, try 12 directions
  // spread on the sphere and keep those whose ring has no gap.
  const auto found = s.initial.begin() + static_cast<std::ptrdiff_t>(s.initial_count);
  const bool all_gaps = std::all_of(s.initial.begin(), found, [](const Candidate& c) { return c.gap; });
  if (s.boundaries && all_gaps) find_initial_pairs(s, s.sphere_dirs, true);
  if (s.initial_count > 0) {
    prune_models(s);
    for (std::size_t c = 0; c < s.initial_count; ++c)
      for (int restart = 0; restart < s.params.restarts; ++restart) optimise_ring(s, s.initial[c], restart);
  }
  if (s.edges || s.corners) search_features(s);
  return s.have_best;
}

namespace {

// The analysis proper; the caller times it.
void analyse(SearchState& s, const Eigen::Vector3d& d, std::span<const Eigen::Vector3d> neighbours, PointResult& r) {
  const AnalysisParams& p = s.params;
  // Neighbours that coincide with d up to rounding carry no direction: leave them out.
  const std::size_t k = std::min(neighbours.size(), static_cast<std::size_t>(p.k));
  const std::size_t ks = std::min(neighbours.size(), static_cast<std::size_t>(p.shape_k));
  const std::size_t used = std::min(neighbours.size(), static_cast<std::size_t>(p.max_neighbours()));
  const double far = used == 0 ? 0.0 : (neighbours[std::max(k, ks) - 1] - d).norm();
  s.kept.clear();
  for (std::size_t j = 0; j < used; ++j)
    if ((neighbours[j] - d).norm() > 1e-9 * far) s.kept.push_back(neighbours[j]);
  set_neighbourhoods(s, d, k, ks);
  r.k_used = static_cast<int>(s.ring_nb.size());

  // Starting normals: the singular vectors of Q - d (section 4), smallest singular value first.
  const LocalFrame frame = local_frame(s.ring_nb.offset);
  const Eigen::Vector3d& lambda = frame.variances;
  const std::array<Eigen::Vector3d, 3>& starts = frame.axes;
  const bool no_extent = s.ring_nb.size() < 3 || !(lambda[2] > 0);
  const bool collinear = !no_extent && lambda[1] <= 1e-12 * lambda[2];
  if (no_extent || collinear) {
    r.status = PointStatus::Degenerate;
    r.normal = canonical_sign(no_extent ? Eigen::Vector3d::UnitZ() : starts[0].normalized());
    r.confidence = 0;
    return;
  }
  search_once(s, starts);
  choose_final(s, starts[0], r);
  s.final_gap = s.result_gap;  // cleared by a retry that resolves it
  retry_with_other_sizes(s, d, starts, k, ks, r);
  fall_back_on_misfit(s, d, k, ks, r);

  if (s.kept.size() != used) {  // translate ring indices back to `neighbours`
    for (int& idx : r.ring) {
      const Eigen::Vector3d& q = s.kept[static_cast<std::size_t>(idx)];
      for (std::size_t j = 0; j < neighbours.size(); ++j)
        if (neighbours[j] == q) {
          idx = static_cast<int>(j);
          break;
        }
    }
  }
}

}  // namespace

void analyse_point(SearchState& s, const Eigen::Vector3d& d, std::span<const Eigen::Vector3d> neighbours,
                   std::uint64_t seed, PointResult& r, StageTimes* times) {
  s.times = times;
  s.rng = Rng(seed);
  r.ring.clear();  // keeps its capacity
  r.status = PointStatus::Ok;
  r.shape = ShapeClass::Flat;
  r.feature_size = r.noise_score = r.ring_score = r.confidence = 0;
  s.final_gap = false;
  if (!times) {
    analyse(s, d, neighbours, r);
    return;
  }
  // "Algorithm logic" (table 2) is everything the named stages do not account for.
  const StageTimes before = *times;
  const auto t0 = std::chrono::steady_clock::now();
  analyse(s, d, neighbours, r);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double named = (times->model - before.model) + (times->one_ring - before.one_ring) +
                       (times->validation - before.validation) + (times->normal - before.normal);
  times->logic += std::max(0.0, total - named);
}

}  // namespace onering::method
