// Section 5 inside the search: the smooth shape models at a candidate normal, the early pass that
// rules out model families far worse than the best (section 3), and the candidates' scores
// e_p + min e_s, keeping the best candidate overall and the best smooth one.

#include "search_state.hpp"

#include "onering/analysis/ring_score.hpp"

#include <algorithm>
#include <limits>

namespace onering::method {

const ShapeFit& shape_fit(SearchState& s, const Eigen::Vector3d& normal) {
  // Section 3 speed-up: a normal within refit_dot of one already fitted reuses its fit.
  for (const CachedFit& c : s.fits)
    if (std::abs(c.normal.dot(normal)) >= s.params.refit_dot) return c.fit;
  const StageTimer timer(s.times, &StageTimes::model);
  s.fits.push_back({normal, fit_shape_models(s.shape_nb, normal, s.params, s.mask)});
  return s.fits.back().fit;
}

bool smooth_is_boundary(const SearchState& s, const Candidate& c) { return s.boundaries && c.feature < 0 && c.gap; }

void consider(SearchState& s, const RingMembers& ring, const Eigen::Vector3d& normal, const TangentProjection& proj) {
  const bool feature = s.fixed_feature >= 0;
  // A feature's ring is scored as it lies on the folded faces (unfolded), not foreshortened by
  // the projection along the average normal (docs/decisions.md, "One-ring score at features").
  if (feature) {
    unfold_ring(s.ring_nb, ring, s.unfolded);
    s.feature_ring_found = true;
  }
  const double ep = ring_score(feature ? s.unfolded : proj, ring, s.params).total;
  const double es =
      feature ? s.features[static_cast<std::size_t>(s.fixed_feature)].score : shape_fit(s, normal).best_score();
  // Section 6: a wedge wider than 0.8 pi (or d outside the ring, which implies a wedge of pi or
  // more) marks the smooth models of this candidate as boundaries.
  const bool gap = !feature && s.boundaries && largest_wedge(proj, ring) > s.params.boundary_wedge_angle;
  auto keep = [&](Candidate& into) {
    into.ring = ring;
    into.normal = normal;
    into.ring_score = ep;
    into.shape_score = es;
    into.gap = gap;
    into.feature = s.fixed_feature;
  };
  if (!s.have_best || ep + es < s.best.score()) {
    keep(s.best);
    s.have_best = true;
  }
  if (!feature && (!s.have_smooth || ep + es < s.best_smooth.score())) {
    keep(s.best_smooth);
    s.have_smooth = true;
  }
}

void prune_models(SearchState& s) {
  // Section 3: after the initial pairs, rule out the models far worse than the best one.
  if (s.fits.empty()) return;
  std::array<double, kSmoothModelCount> best_of;
  best_of.fill(std::numeric_limits<double>::infinity());
  for (const CachedFit& c : s.fits)
    for (std::size_t m = 0; m < best_of.size(); ++m) best_of[m] = std::min(best_of[m], c.fit.model[m].score);
  const double best = *std::min_element(best_of.begin(), best_of.end());
  for (std::size_t m = 1; m < best_of.size(); ++m)  // flat (m = 0) always stays
    s.mask[m] = best_of[m] <= s.params.prune_factor * best + s.params.prune_margin;
}

}  // namespace onering::method
