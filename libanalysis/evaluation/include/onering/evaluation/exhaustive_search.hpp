#pragma once
/// \file evaluation/exhaustive_search.hpp
/// The optimisation check of paper section 7.3: for a small neighbourhood, every one-ring there is
/// (every subset P of Q with at least three points, each at its fixed-point normal) is validated
/// and scored with the score the heuristic minimises, e_p + min_s e_s (figure 2), and the optimum
/// is compared with the heuristic's result for the same neighbourhood.
///
/// The enumeration, for each subset P and each of four starting normals — the heuristic's three (the
/// singular vectors of Q - d, section 4) and the normal of the plane through d fitted to P itself:
/// order P by angle about the normal, n = normal_from_ring(P), re-project, re-order, until the
/// order and the normal no longer change (at most ExhaustiveOptions::max_iterations rounds); the
/// pair is kept when validate_ring accepts it there (n' = normal_from_ring(P), <n, n'> >
/// min_normal_dot, P valid under n'), as (P, n'), the pair the heuristic keeps. Several starts
/// matter: on contour samples the first singular vector can lie in the surface (figure 1c), and on
/// exact lattices a singular vector can be parallel to a member's offset, which then projects onto
/// d and has no angle. Of the pairs one subset yields, the lowest-scoring is kept. Cost: 2^k
/// subsets, so k <= ExhaustiveOptions::max_k.

#include "onering/analysis/neighbourhood.hpp"
#include "onering/analysis/one_ring.hpp"
#include "onering/analysis/params.hpp"
#include "onering/analysis/point_analysis.hpp"
#include "onering/core/run_control.hpp"
#include "onering/evaluation/synthetic.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace onering::evaluation {

/// The score of figure 2 of one (one-ring, normal) pair: e_p of the ring projected with the normal
/// (ring_score) plus the best smooth model's e_s at the normal (fit_shape_models(...).best_score()),
/// taken at the better of n and -n: the orientation of a normal is not part of the method
/// (docs/decisions.md, "Normal sign"), but fit_shape_models is not exactly symmetric under n -> -n
/// (an exact hexagonal saddle's 6-ring: e_s = 0 at +z, 0.1 at -z), and the heuristic reports its
/// normal with a sign chosen after the fit.
struct PairScore {
  double ring_score = 0;   ///< e_p
  double shape_score = 0;  ///< min_s e_s
  [[nodiscard]] double total() const { return ring_score + shape_score; }
};

/// Scores (ring, normal) on d's neighbourhood: the first params.k neighbours for e_p, the first
/// params.shape_k for e_s, exactly as the heuristic scores a candidate.
/// \pre ring holds >= 3 distinct indices into the first params.k neighbours, counter-clockwise
///      about `normal` (unit).
PairScore score_pair(const Eigen::Vector3d& d, std::span<const Eigen::Vector3d> neighbours, const RingMembers& ring,
                     const Eigen::Vector3d& normal, const AnalysisParams& params);

struct ExhaustiveOptions {
  int max_iterations = 8;                ///< order <-> normal rounds per subset and start
  double fixed_point_tolerance = 1e-12;  ///< |n_next - n| below this (and the same order): converged
  int max_k = 20;                        ///< refuse larger neighbourhoods (2^k subsets)
  bool keep_valid = false;               ///< also return every valid pair (ExhaustiveResult::valid)
};

/// One valid (one-ring, normal) pair of the enumeration.
struct ScoredRing {
  RingMembers ring;  ///< indices into the neighbours, counter-clockwise about `normal`
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  PairScore score;
};

struct ExhaustiveResult {
  bool found = false;             ///< some subset gave a valid pair
  ScoredRing best;                ///< the optimum (lowest PairScore::total(); the first found on ties)
  std::size_t subsets = 0;        ///< subsets of >= 3 points enumerated
  std::size_t valid_rings = 0;    ///< subsets with at least one valid pair
  std::vector<ScoredRing> valid;  ///< with ExhaustiveOptions::keep_valid: the best pair of each valid subset
};

/// The exhaustive search over the first params.k neighbours of d (nearest first, d excluded); the
/// shape models use the first params.shape_k. Deterministic.
/// \throws ParameterError when params.k > options.max_k or params are invalid.
ExhaustiveResult exhaustive_ring_search(const Eigen::Vector3d& d, std::span<const Eigen::Vector3d> neighbours,
                                        const AnalysisParams& params, const ExhaustiveOptions& options = {});

/// The comparison of section 7.3 on the synthetic cases: interior samples of every shape and
/// pattern at a few noise levels (tangential = normal = each level), each with the exhaustive
/// optimum and the heuristic's score for the same neighbourhood (analyze_neighbourhood with the
/// same params but noise_refit off, its ring and normal re-scored with score_pair, so both are
/// scored identically).
struct GapParams {
  std::vector<synthetic::Shape> shapes{std::begin(synthetic::kShapes), std::end(synthetic::kShapes)};
  std::vector<synthetic::Pattern> patterns{std::begin(synthetic::kPatterns), std::end(synthetic::kPatterns)};
  std::vector<double> levels{0.0, 0.2, 0.5};  ///< tangential = normal noise of each case
  int repeats = 1;
  std::uint64_t seed = 1;  ///< case seeds as evaluation::sample_seed
  double curvature = 1.0;
  int k = 12;  ///< |Q|, for both the one-ring and the shape models (analysis.k and shape_k are set to it)
  /// The heuristic's parameters. Default: AnalysisParams{} with no feature models, because the
  /// enumeration minimises e_p + the smooth models' e_s, which is the heuristic's objective only
  /// without the edge, corner and boundary models of section 6.
  AnalysisParams analysis{};
  /// The relative gap is (heuristic - optimum) / (optimum + epsilon): exact lattices have an
  /// optimum of 0 (a flat hexagonal 6-ring scores e_p = e_s = 0).
  double epsilon = 1e-3;
  ExhaustiveOptions search{};
};

/// One case of the comparison.
struct GapCase {
  synthetic::Shape shape = synthetic::Shape::Flat;
  synthetic::Pattern pattern = synthetic::Pattern::Grid;
  double tangential = 0, normal = 0;
  int repeat = 0;
  std::uint64_t seed = 0;
  std::size_t subsets = 0, valid_rings = 0;
  bool optimum_found = false;    ///< the enumeration found a valid pair
  bool heuristic_found = false;  ///< the heuristic returned a one-ring (status Ok)
  bool heuristic_valid = false;  ///< and it is valid under its normal (ring_is_valid_under)
  PairScore optimum, heuristic;
  int optimum_ring_size = 0, heuristic_ring_size = 0;
  bool same_ring = false;  ///< same member set
  double normal_dot = 0;   ///< |<optimum normal, heuristic normal>|
  double abs_gap = 0;      ///< heuristic - optimum (both found; else 0)
  double rel_gap = 0;      ///< abs_gap / (optimum + epsilon)
  double seconds = 0;      ///< time of the enumeration
};

struct GapResult {
  GapParams params;
  std::vector<GapCase> cases;  ///< ordered by shape, pattern, level, repeat
  double seconds = 0;
};

/// Runs the comparison, parallel over cases. Everything but the times is identical for any thread
/// count. \throws ParameterError for invalid params, Cancelled when the callback asks to stop.
GapResult run_gap_comparison(const GapParams& params, const RunControl& control = {});

/// Statistics of the gaps over the cases where both the optimum and the heuristic were found.
struct GapSummary {
  std::size_t cases = 0, compared = 0;
  std::size_t within_2_percent = 0;  ///< rel_gap <= 0.02
  std::size_t heuristic_below = 0;   ///< heuristic < optimum - 1e-9 (the enumeration missed a ring)
  std::size_t same_ring = 0;
  double mean_rel = 0, sd_rel = 0, max_rel = 0, var_rel = 0;
  double mean_abs = 0, max_abs = 0;
};
GapSummary summarise(const GapResult& result);

}  // namespace onering::evaluation
