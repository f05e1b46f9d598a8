#pragma once
// The per-point search of figure 2, as stages over one per-thread working state.
//
//   initial pairs (section 4)  ->  ring optimisation (4.2)  ->  model choice (5)
//        -> feature search (6)  ->  final choice (6)  ->  adaptive retry (6.1)
//
// SearchState holds every buffer the stages use, so analysing a point does not allocate once
// the buffers have grown to the neighbourhood size. One SearchState per thread.

#include "onering/analysis/analyze.hpp"
#include "onering/analysis/feature_models.hpp"
#include "onering/analysis/neighbourhood.hpp"
#include "onering/analysis/one_ring.hpp"
#include "onering/analysis/params.hpp"
#include "onering/analysis/shape_models.hpp"
#include "onering/core/rng.hpp"

#include "ring_scorer.hpp"

#include <Eigen/Core>

#include <array>
#include <chrono>
#include <vector>

namespace onering::method {

/// A (one-ring, normal) pair that passed validation, with its scores.
struct Candidate {
  RingMembers ring;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double ring_score = 0;   // e_p
  double shape_score = 0;  // min e_s, or the feature model's e_s
  bool gap = false;        // a wedge wider than boundary_wedge_angle: its smooth models are boundaries
  int feature = -1;        // index into SearchState::features for an edge/corner candidate, -1 for smooth
  [[nodiscard]] double score() const { return ring_score + shape_score; }
};

/// Shape models fitted at one normal (section 3's speed-up reuses them for nearby normals).
struct CachedFit {
  Eigen::Vector3d normal;
  ShapeFit fit;
};

inline constexpr std::size_t kMaxSeedsPerRing = 6;  // wedge pairs (triplets) per ring, widest first
inline constexpr std::size_t kMaxFeatures = 12;     // feature models fitted per point and neighbourhood
inline constexpr std::size_t kPrefixTries = 3;      // prefixes validated per sampled removal round
inline constexpr int kMaxRemovalRounds = 8;         // removal rounds per optimisation (a bound, rarely reached)

struct SearchState {
  explicit SearchState(const AnalysisParams& p);

  const AnalysisParams& params;
  StageTimes* times = nullptr;  // the stages' time is added here when not null
  Rng rng{0};
  bool boundaries = false, edges = false, corners = false;
  // The point lies in a region the noise gate found noisy (noise_refit.hpp): its normal will be
  // refitted, a retry cannot resolve a noise score, and the noise hides creases at the one-ring's
  // scale, so only the gap retries run and no edge or corner models are offered.
  bool noisy = false;

  // The neighbourhoods of the current size: Q for the one-ring, and the shape models' Q.
  Neighbourhood ring_nb, shape_nb;
  std::vector<Eigen::Vector3d> kept;  // neighbours without near-duplicates of d
  TangentProjection proj, reproj, unfolded;

  // Ring optimisation (section 4.2)
  RingMembers ring, trial;
  std::vector<int> scratch;
  std::vector<double> delta;
  RingScorer scorer, pair_scorer;
  RingMembers pair_ring;
  std::vector<char> member;  // per neighbour: in `trial`
  RingMembers by_angle;      // all of Q by projected angle under `proj` (the removal check's walk)
  std::vector<int> removed;  // the removal sequence of one round (indices into Q)
  RingMembers round_start, without;
  std::vector<double> prefix_score;  // e_p after each removal of the round (index = removals)
  std::vector<std::size_t> order;
  Eigen::Vector3d cand_normal = Eigen::Vector3d::UnitZ();  // normal of the last valid try_prefix

  // Candidates
  std::vector<Candidate> initial;  // grows to the number of starting normals, then is reused
  std::size_t initial_count = 0;
  Candidate best;         // the best candidate of any kind
  Candidate best_smooth;  // the best smooth candidate
  bool have_best = false, have_smooth = false;

  // Shape models (section 5)
  std::vector<CachedFit> fits;
  ModelMask mask = kAllSmoothModels;

  // Section 6: edge and corner models of this point, and the candidate being optimised
  std::vector<FeatureFit> features;
  std::vector<std::array<Eigen::Vector3d, 3>> seeds;
  std::vector<int> seed_planes;
  std::vector<Eigen::Vector3d> wedge_normal;
  std::vector<Eigen::Vector3d> ridge_dirs;
  int fixed_feature = -1;   // >= 0 while optimising a feature candidate (its normal is fixed)
  Candidate feature_start;  // the feature candidate's first ring
  bool feature_split_each_ring = false;  // every ring of the current feature model must split
  bool feature_ring_found = false;       // a ring of the current feature model joined the candidates
  std::vector<Eigen::Vector3d> sphere_dirs;

  // Section 6.1
  PointResult alt;          // a retry's result
  std::vector<Eigen::Vector3d> jet_points;  // d and Q for the misfit fallback's jet
  std::vector<double> jet_angles;           // Q's angles around d at a normal
  bool result_gap = false;  // the last final choice's ring fails the no-gap test
  bool final_gap = false;   // the result's ring still fails it after the retries (gap_jet_k)
};

/// Adds the time of its scope to one stage of StageTimes (table 2), when timing is on.
class StageTimer {
 public:
  StageTimer(StageTimes* times, double StageTimes::*stage)
      : times_(times),
        stage_(stage),
        start_(times ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{}) {}
  ~StageTimer() {
    if (times_) times_->*stage_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  StageTimes* times_;
  double StageTimes::*stage_;
  std::chrono::steady_clock::time_point start_;
};

// --- The stages, in the order of figure 2 (one file each) ------------------------------------

/// initial_pairs.cpp (section 4): from each start normal, iterate ring <-> normal up to
/// max_iterations times; keep each new valid pair as an initial candidate. With
/// `require_no_gap` (section 6.1's extra directions) only pairs without a gap count.
/// True when a new pair was found.
bool find_initial_pairs(SearchState& s, std::span<const Eigen::Vector3d> starts, bool require_no_gap);

/// ring_optimisation.cpp (section 4.2): removal rounds from `start`; restart 0 greedy, the
/// others by importance sampling. Every validated ring becomes a candidate.
void optimise_ring(SearchState& s, const Candidate& start, int restart);

/// model_choice.cpp (section 5): the smooth models at a normal (cached), the early ruling-out of
/// model families, and the bookkeeping of the best candidates (score e_p + min e_s).
const ShapeFit& shape_fit(SearchState& s, const Eigen::Vector3d& normal);
void prune_models(SearchState& s);
void consider(SearchState& s, const RingMembers& ring, const Eigen::Vector3d& normal, const TangentProjection& proj);
/// A smooth candidate whose ring has a gap is a boundary (with boundaries on).
bool smooth_is_boundary(const SearchState& s, const Candidate& c);

/// feature_search.cpp (section 6): edge and corner models seeded by the rings' wedges, validated
/// both ways, joining the candidates with their normal fixed.
void search_features(SearchState& s);

/// The other direction of a feature candidate's cross-validation (section 6): walking around
/// `ring` under `proj`, its wedges split into consecutive groups matching the planes of
/// s.features[s.fixed_feature]. Always true unless s.feature_split_each_ring.
bool feature_ring_splits(SearchState& s, const RingMembers& ring, const TangentProjection& proj);

/// final_choice.cpp (section 6): the reported normal, ring, class, scores and confidence.
/// Sets s.result_gap. `fallback_normal` is used when no pair was valid.
void choose_final(SearchState& s, const Eigen::Vector3d& fallback_normal, PointResult& result);

/// The retries `p` asks for, with Auto resolved: Full with feature models, Gaps without.
AdaptiveK retry_mode(const AnalysisParams& p);

/// adaptive_retry.cpp (section 6.1): when the result needs it, retry with smaller and larger
/// neighbourhoods; a retry replaces `result` only when it resolves the trigger.
void retry_with_other_sizes(SearchState& s, const Eigen::Vector3d& d, const std::array<Eigen::Vector3d, 3>& starts,
                            std::size_t k, std::size_t shape_k, PointResult& result);

/// misfit_fallback.cpp: a smooth or boundary result still above retry_score after the retries
/// takes the normal of a jet over d and the first max(k, shape_k) kept neighbours where the
/// search tilted a half disk shut (Q has a gap around d at the jet's normal, none at the
/// result's), the jet is well posed (conditioning at least params.misfit_jet_conditioning) and
/// the smooth models score below params.misfit_jet_ratio times the result's score there (a
/// smooth class is re-decided at that normal). Uses the base neighbourhoods: call it after the
/// retries restored them.
void fall_back_on_misfit(SearchState& s, const Eigen::Vector3d& d, std::size_t k, std::size_t shape_k,
                         PointResult& result);

/// point_search.cpp: one search at the current neighbourhood sizes (initial pairs, optimisation,
/// features); false when no pair was valid.
bool search_once(SearchState& s, const std::array<Eigen::Vector3d, 3>& starts);
/// Both neighbourhoods from the first k and shape_k kept neighbours.
void set_neighbourhoods(SearchState& s, const Eigen::Vector3d& d, std::size_t k, std::size_t shape_k);

/// The whole method for one point (figure 2). `neighbours` nearest first, d not among them;
/// `result.ring` indexes `neighbours`.
void analyse_point(SearchState& s, const Eigen::Vector3d& d, std::span<const Eigen::Vector3d> neighbours,
                   std::uint64_t seed, PointResult& result, StageTimes* times);

}  // namespace onering::method
