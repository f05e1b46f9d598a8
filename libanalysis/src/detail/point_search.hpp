#pragma once
// The per-point search of figure 2: initial (one-ring, normal) pairs from the three singular
// vectors, optimisation by removal (section 4.2), shape models (section 5), the edge, corner and
// boundary models and the modified search of section 6, and the final choice.
// One PointSearch per thread: it owns every buffer, so the per-point loop does not allocate
// once the buffers have grown to the neighbourhood size.

#include "onering/analysis/analyze.hpp"
#include "onering/analysis/feature_models.hpp"
#include "onering/analysis/neighbourhood.hpp"
#include "onering/analysis/one_ring.hpp"
#include "onering/analysis/params.hpp"
#include "onering/analysis/ring_score.hpp"
#include "onering/analysis/shape_models.hpp"

#include "onering/core/rng.hpp"

#include <Eigen/Core>

#include <array>
#include <span>
#include <vector>

namespace onering::detail {

class PointSearch {
 public:
  explicit PointSearch(const AnalysisParams& params);

  /// Analyses d with its neighbours (nearest first). `ring` of the result indexes `neighbours`.
  /// When `times` is not null, the stages' durations are added to it.
  void run(const Eigen::Vector3d& d, std::span<const Eigen::Vector3d> neighbours, std::uint64_t seed,
           PointResult& result, StageTimes* times);

 private:
  struct Candidate {
    RingMembers ring;
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
    double ring_score = 0;
    double shape_score = 0;
    bool gap = false;  // a wedge wider than boundary_wedge_angle: its smooth models are boundaries
    int feature = -1;  // index into features_ for an edge/corner candidate, -1 for a smooth one
    [[nodiscard]] double score() const { return ring_score + shape_score; }
  };
  struct CachedFit {
    Eigen::Vector3d normal;
    ShapeFit fit;
  };

  // one search at the current neighbourhood sizes; false when no pair was valid
  bool search(const std::array<Eigen::Vector3d, 3>& starts);
  bool initial_pairs(std::span<const Eigen::Vector3d> starts, bool require_no_gap);
  void optimise(const Candidate& start, int restart);
  void consider(const RingMembers& ring, const Eigen::Vector3d& normal, const TangentProjection& proj);
  void feature_search();
  void add_feature_seeds(const RingMembers& ring, const Eigen::Vector3d& normal);
  const ShapeFit& shape_fit(const Eigen::Vector3d& normal);
  void prune_models();
  bool removable(const RingMembers& ring, std::size_t pos) const;
  bool try_prefix(const RingMembers& start, std::size_t count, const Eigen::Vector3d& normal);
  std::size_t pick_removal(bool greedy);
  bool pick_pair(std::size_t& first, std::size_t& second);
  void finish(const Eigen::Vector3d& fallback_normal, PointResult& result);
  void set_neighbourhoods(const Eigen::Vector3d& d, std::size_t k, std::size_t shape_k);
  [[nodiscard]] bool smooth_is_boundary(const Candidate& c) const;

  const AnalysisParams& params_;
  StageTimes* times_ = nullptr;
  Rng rng_{0};
  bool boundaries_ = false, edges_ = false, corners_ = false;

  Neighbourhood ring_nb_, shape_nb_;
  std::vector<Eigen::Vector3d> kept_;  // neighbours without near-duplicates of d
  TangentProjection proj_, reproj_, unfolded_;
  RingMembers ring_, trial_;
  std::vector<int> scratch_;
  std::vector<double> delta_;
  RingScorer scorer_, pair_scorer_;
  RingMembers pair_ring_;
  std::vector<char> member_;  // per neighbour: in trial_
  std::vector<int> removed_;  // the removal sequence of one optimisation round (indices into Q)
  RingMembers round_start_, without_;
  std::vector<double> prefix_score_;  // e_p after each removal of the round (index = removals)
  std::vector<std::size_t> order_;
  static constexpr std::size_t kPrefixTries = 3;  // prefixes validated per sampled round
  Eigen::Vector3d cand_normal_ = Eigen::Vector3d::UnitZ();  // normal of the last valid try_prefix
  std::vector<Candidate> initial_;  // grows to the number of starting normals, then is reused
  std::size_t initial_count_ = 0;
  Candidate best_;                  // the best candidate of any kind
  Candidate best_smooth_;           // the best smooth candidate
  bool have_best_ = false, have_smooth_ = false;
  std::vector<CachedFit> fits_;
  ModelMask mask_ = kAllSmoothModels;

  // section 6: edge and corner models of this point, and the candidate being optimised
  std::vector<FeatureFit> features_;
  std::vector<std::array<Eigen::Vector3d, 3>> seeds_;
  std::vector<int> seed_planes_;
  std::vector<Eigen::Vector3d> wedge_normal_;
  std::vector<Eigen::Vector3d> ridge_dirs_;
  int fixed_feature_ = -1;  // >= 0 while optimising a feature candidate (its normal is fixed)
  std::vector<Eigen::Vector3d> sphere_dirs_;
  PointResult alt_;  // a retry's result (section 6.1)
  bool result_gap_ = false;  // the last finish()'s ring fails the no-gap test
};

}  // namespace onering::detail
