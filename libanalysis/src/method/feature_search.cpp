// Section 6: edge and corner models. Pairs (triplets) of one-ring wedges whose normals differ by
// more than pi/3 (pi/4) seed the planes of an edge (corner). A model whose normal passes the
// section 4 validity check (the ring built with that normal is valid and gives back that normal)
// and whose ring's wedges split into two (three) consecutive groups matching its planes joins the
// candidates, with its normal fixed, and is optimised like the smooth ones (the edge / corner
// normals join the outer loop of figure 2).

#include "search_state.hpp"

#include "onering/analysis/normal_from_ring.hpp"

#include <algorithm>
#include <cmath>

namespace onering::method {

namespace {

bool same_planes(const FeatureFit& a, const FeatureFit& b, double dot) {
  if (a.plane_count != b.plane_count) return false;
  for (std::size_t p = 0; p < static_cast<std::size_t>(a.plane_count); ++p) {
    bool matched = false;
    for (std::size_t o = 0; o < static_cast<std::size_t>(b.plane_count) && !matched; ++o)
      matched = std::abs(a.planes[p].normal.dot(b.planes[o].normal)) >= dot;
    if (!matched) return false;
  }
  return true;
}

// The widest wedge pairs (triplets) of one ring, a few of each kind, appended to s.seeds.
void add_feature_seeds(SearchState& s, const RingMembers& ring, const Eigen::Vector3d& normal) {
  const AnalysisParams& p = s.params;
  if (ring.size() < 3) return;
  s.proj.project(s.ring_nb, normal);
  wedge_normals(s.ring_nb, s.proj, ring, s.wedge_normal);
  const std::vector<Eigen::Vector3d>& w = s.wedge_normal;
  const std::size_t m = w.size();
  auto angle = [&](std::size_t a, std::size_t b) { return std::acos(std::clamp(w[a].dot(w[b]), -1.0, 1.0)); };
  struct Seed {
    double spread;
    std::array<std::size_t, 3> w;
    int planes;
  };
  std::array<Seed, 64> found{};  // a small fixed buffer: no allocation per point
  std::size_t nfound = 0;
  auto offer = [&](const Seed& seed) {
    if (nfound < found.size()) found[nfound++] = seed;
  };
  for (std::size_t a = 0; a < m; ++a) {
    if (w[a].squaredNorm() == 0) continue;
    for (std::size_t b = a + 1; b < m; ++b) {
      if (w[b].squaredNorm() == 0) continue;
      const double ab = angle(a, b);
      if (s.edges && ab > p.edge_min_angle) offer({ab, {a, b, 0}, 2});
      if (!s.corners || ab <= p.corner_min_angle) continue;
      for (std::size_t c = b + 1; c < m; ++c) {
        if (w[c].squaredNorm() == 0) continue;
        const double ac = angle(a, c), bc = angle(b, c);
        if (ac > p.corner_min_angle && bc > p.corner_min_angle) offer({std::min({ab, ac, bc}), {a, b, c}, 3});
      }
    }
  }
  std::sort(found.begin(), found.begin() + static_cast<std::ptrdiff_t>(nfound),
            [](const Seed& x, const Seed& y) { return x.spread > y.spread; });
  std::size_t edges = 0, corners = 0;
  for (std::size_t i = 0; i < nfound; ++i) {
    std::size_t& count = found[i].planes == 2 ? edges : corners;
    if (count >= kMaxSeedsPerRing) continue;
    ++count;
    std::array<Eigen::Vector3d, 3> seed{};
    for (std::size_t k = 0; k < static_cast<std::size_t>(found[i].planes); ++k) seed[k] = w[found[i].w[k]];
    s.seeds.push_back(seed);
    s.seed_planes.push_back(found[i].planes);
  }
}

// The section 4 check with the feature model's normal: the ring built with it is valid under it
// and gives back that normal. Leaves the ring in s.ring and its projection in s.proj.
bool feature_normal_is_valid(SearchState& s, const FeatureFit& f) {
  const AnalysisParams& p = s.params;
  {
    const StageTimer timer(s.times, &StageTimes::one_ring);
    s.proj.project(s.ring_nb, f.normal);
    ring_from_projection(s.ring_nb, s.proj, p, s.ring, s.scratch);
  }
  Eigen::Vector3d back;
  {
    const StageTimer timer(s.times, &StageTimes::normal);
    back = normal_from_ring(s.ring_nb, s.proj, s.ring, p);
  }
  const StageTimer timer(s.times, &StageTimes::validation);
  return back.squaredNorm() > 0 && back.dot(f.normal) > p.min_normal_dot &&
         ring_is_valid_under(s.ring_nb, s.proj, s.ring, s.scratch);
}

}  // namespace

bool feature_ring_splits(SearchState& s, const RingMembers& ring, const TangentProjection& proj) {
  if (!s.feature_split_each_ring) return true;
  // A ring with a gap does not go round d, so its wedges say little about the faces around it.
  if (largest_wedge(proj, ring) > s.params.boundary_wedge_angle) return false;
  wedge_normals(s.ring_nb, proj, ring, s.wedge_normal);
  return wedges_match_planes(s.wedge_normal, s.features[static_cast<std::size_t>(s.fixed_feature)], s.params);
}

void search_features(SearchState& s) {
  s.seeds.clear();
  s.seed_planes.clear();
  // A gated point (noise_refit.hpp): noise hides creases at the one-ring's scale, and its wedge
  // normals make nearly every wedge pair a seed whose model resolves nothing; the refit replaces
  // its normal anyway (docs/decisions.md, "Noise", item 6).
  if (s.noisy) return;
  if (s.have_smooth) add_feature_seeds(s, s.best_smooth.ring, s.best_smooth.normal);
  for (std::size_t c = 0; c < s.initial_count; ++c) add_feature_seeds(s, s.initial[c].ring, s.initial[c].normal);
  const bool surrounded = s.have_smooth && !s.best_smooth.gap;  // see the split below
  for (std::size_t i = 0; i < s.seeds.size() && s.features.size() < kMaxFeatures; ++i) {
    const auto planes = static_cast<std::size_t>(s.seed_planes[i]);
    FeatureFit f;
    {
      const StageTimer timer(s.times, &StageTimes::model);
      f = fit_feature(s.shape_nb, std::span(s.seeds[i]).first(planes), s.params);
    }
    if (!f.fitted()) continue;
    if (std::any_of(s.features.begin(), s.features.end(),
                    [&](const FeatureFit& g) { return same_planes(f, g, s.params.refit_dot); }))
      continue;
    if (!feature_normal_is_valid(s, f)) continue;
    // The split into consecutive wedge groups (section 6). Under noise the thin wedges of a dense
    // ring of 15-20 members have normals far from both faces, while the optimised rings of 5-7
    // members split cleanly. So where the model's planes fit to within noise (a residual without
    // a trend) at a point the smooth search found surrounded (its best ring has no gap), a model
    // whose dense ring does not split still runs, and the split is asked of every ring it tries
    // instead: the paper's "only try one-rings which are valid ... we additionally check". On
    // clean data, and at a boundary, where a partial ring of a curved surface splits into groups
    // trivially, the dense ring must split (docs/decisions.md, "Which ring must split").
    wedge_normals(s.ring_nb, s.proj, s.ring, s.wedge_normal);
    const bool dense_splits = wedges_match_planes(s.wedge_normal, f, s.params);
    if (!dense_splits && !(surrounded && f.noisy)) continue;
    s.features.push_back(f);
    s.fixed_feature = static_cast<int>(s.features.size() - 1);
    s.feature_split_each_ring = !dense_splits;
    s.feature_ring_found = false;
    if (dense_splits) consider(s, s.ring, f.normal, s.proj);
    s.feature_start.ring = s.ring;  // reuses its capacity
    s.feature_start.normal = f.normal;
    for (int restart = 0; restart < s.params.restarts; ++restart) optimise_ring(s, s.feature_start, restart);
    s.feature_split_each_ring = false;
    s.fixed_feature = -1;
    if (!s.feature_ring_found) s.features.pop_back();  // no candidate refers to it
  }
}

}  // namespace onering::method
