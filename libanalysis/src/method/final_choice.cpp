// Section 6's final decision. An edge or corner whose planes are close to parallel is a boundary
// (with boundaries on) or yields to the best smooth candidate; a smooth candidate flagged as
// boundary is a boundary; otherwise the best model as usual. Then the reported normal (a feature's
// face or bisector), the confidence, and the local sign convention.

#include "search_state.hpp"

#include "onering/analysis/confidence.hpp"
#include "onering/analysis/local_frame.hpp"
#include "onering/analysis/normal_from_ring.hpp"
#include "onering/analysis/ring_score.hpp"

#include <Eigen/Geometry>

#include <algorithm>

namespace onering::method {

namespace {

// What the chosen model says about the reported normal and its sign.
struct ModelOutcome {
  double residual = 0;     // the confidence's noise term
  bool one_sided = false;  // the model has a convex side the normal points to
  int side = 1;
};

// The best smooth model at n (ridge directions 2 and 3 from the best edge model), optionally
// cross-checked against the sine-edge normal of the same ring (NormalWeighting::Validated).
ModelOutcome smooth_outcome(SearchState& s, const Candidate* chosen, Eigen::Vector3d& n, PointResult& r) {
  const AnalysisParams& p = s.params;
  // Ridge directions 2 and 3 (section 5): the edge model's planes intersected with the tangent plane.
  s.ridge_dirs.clear();
  const FeatureFit* best_edge = nullptr;
  for (const FeatureFit& f : s.features)
    if (f.kind == ShapeClass::Edge && (!best_edge || f.score < best_edge->score)) best_edge = &f;
  if (best_edge)
    for (std::size_t i = 0; i < 2; ++i) s.ridge_dirs.push_back(best_edge->planes[i].normal.cross(n));
  ShapeFit fit;
  {
    const StageTimer timer(s.times, &StageTimes::model);
    fit = fit_shape_models(s.shape_nb, n, p, kAllSmoothModels, s.ridge_dirs);
  }
  if (chosen && p.normal_weighting == NormalWeighting::Validated) {
    // The chosen ring's normal by the other weighting (the search used angle weights), kept when
    // it is valid for the ring and the shape models explain Q better with it: the cross-validation
    // of section 3, applied to the choice of normal formula.
    AnalysisParams sine = p;
    sine.normal_weighting = NormalWeighting::SineEdge;
    s.proj.project(s.ring_nb, n);
    const Eigen::Vector3d n2 = normal_from_ring(s.ring_nb, s.proj, chosen->ring, sine);
    if (n2.squaredNorm() > 0 && n2.dot(n) > p.min_normal_dot) {
      s.reproj.project(s.ring_nb, n2);
      if (ring_is_valid_under(s.ring_nb, s.reproj, chosen->ring, s.scratch)) {
        ShapeFit fit2;
        {
          const StageTimer timer(s.times, &StageTimes::model);
          fit2 = fit_shape_models(s.shape_nb, n2, p, kAllSmoothModels, s.ridge_dirs);
        }
        if (fit2.best_score() < fit.best_score()) {
          n = n2;
          fit = fit2;
          r.ring_score = ring_score(s.reproj, chosen->ring, p).total;
        }
      }
    }
  }
  r.shape = static_cast<ShapeClass>(fit.best);
  r.noise_score = fit.best_score();
  r.feature_size = fit.feature_size();
  ModelOutcome out;
  out.residual = fit.min_residual();
  out.one_sided = fit.best == SmoothModel::Bowl || fit.best == SmoothModel::Ridge;
  out.side = fit.of(fit.best).side;
  if (chosen && smooth_is_boundary(s, *chosen)) {
    r.shape = ShapeClass::Boundary;
    out.one_sided = false;
  }
  // Near a sharp feature but not on it (docs/decisions.md, "Which normal at a sharp feature"):
  // when a validated edge or corner model explains Q better than any smooth model and d lies on
  // one of its planes, d gets that plane's normal; the class stays the smooth one (a face).
  const FeatureFit* face = nullptr;
  for (const FeatureFit& f : s.features)
    if (f.on_one_face() && f.min_plane_angle >= p.feature_plane_angle && f.plane_residual < out.residual &&
        (!face || f.plane_residual < face->plane_residual))
      face = &f;
  if (face) {
    const Eigen::Vector3d fn = face->reported_normal();
    n = on_side_of(fn, n);
    out.one_sided = false;
  }
  return out;
}

}  // namespace

void choose_final(SearchState& s, const Eigen::Vector3d& fallback_normal, PointResult& r) {
  const AnalysisParams& p = s.params;
  const FeatureFit* feature = nullptr;
  if (s.have_best && s.best.feature >= 0) {
    feature = &s.features[static_cast<std::size_t>(s.best.feature)];
    if (feature->min_plane_angle < p.feature_plane_angle && !s.boundaries) feature = nullptr;
  }
  const Candidate* chosen = feature ? &s.best : (s.have_smooth ? &s.best_smooth : nullptr);
  Eigen::Vector3d n = chosen ? chosen->normal : fallback_normal;
  r.ring.clear();
  if (chosen) r.ring.assign(chosen->ring.begin(), chosen->ring.end());
  r.status = chosen ? PointStatus::Ok : PointStatus::NoValidRing;
  r.ring_score = chosen ? chosen->ring_score : 0;
  ModelOutcome out;
  if (feature && feature->min_plane_angle < p.feature_plane_angle) {
    r.shape = ShapeClass::Boundary;  // "if the planes are close to flat we return a boundary"
    r.noise_score = fit_shape_models(s.shape_nb, n, p).of(SmoothModel::Flat).score;  // the boundary score
    r.feature_size = 0;
    out.residual = r.noise_score;
  } else if (feature) {
    r.shape = feature->kind;
    r.noise_score = feature->score;
    r.feature_size = feature->dihedral;  // docs/decisions.md: the interior angle between the faces
    out.residual = feature->plane_residual;
    n = feature->reported_normal();  // the face d lies on, or the average on the feature itself
    out.one_sided = true;            // fit_feature orients the planes to the convex side
  } else {
    out = smooth_outcome(s, chosen, n, r);
  }
  r.confidence = chosen ? confidence(out.residual, r.ring_score, p) : 0.0;
  // the no-gap test of section 6.1 on the final ring, for the retries
  s.proj.project(s.ring_nb, n);
  s.result_gap = !chosen || largest_wedge(s.proj, chosen->ring) > p.boundary_wedge_angle;
  // Local sign convention (docs/decisions.md): one-sided models point to their convex side,
  // other shapes get their largest-magnitude component positive.
  const bool flip = out.one_sided ? out.side < 0 : needs_canonical_flip(n);
  if (flip) {
    n = -n;
    std::reverse(r.ring.begin(), r.ring.end());
  }
  r.normal = n;
}

}  // namespace onering::method
