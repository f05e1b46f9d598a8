#pragma once
// Private: the incremental one-ring score behind the optimisation of section 4.2.

#include "onering/analysis/neighbourhood.hpp"
#include "onering/analysis/one_ring.hpp"
#include "onering/analysis/params.hpp"

#include <cstddef>
#include <vector>

namespace onering {

/// e_p of a ring and of every ring with one member removed, each in O(1) after an O(n) setup:
/// the optimisation of section 4.2 scores all single removals at every step.
/// Equal to ring_score / ring_score_without up to rounding (tested).
class RingScorer {
 public:
  /// Takes the ring's projected geometry. \pre ring has at least 3 members.
  void reset(const TangentProjection& proj, const RingMembers& ring, const AnalysisParams& params);
  [[nodiscard]] std::size_t size() const { return x_.size(); }
  /// e_p of the current ring.
  [[nodiscard]] double total() const;
  /// e_p of the current ring without the member at position i (ring must keep >= 3 members).
  [[nodiscard]] double without(std::size_t i) const;
  /// Removes the member at position i (O(n) moves, O(1) score updates).
  void remove(std::size_t i);

 private:
  [[nodiscard]] double radius_term(std::size_t prev, std::size_t cur, std::size_t next, double a_prev,
                                   double a_next) const;
  [[nodiscard]] double convexity_term(std::size_t prev, std::size_t cur, std::size_t next) const;
  [[nodiscard]] double angle_mean(double sum_sq, std::size_t n) const;
  [[nodiscard]] double combine(double angle, double radius, double cx, double cy, double rmax, double convex,
                               std::size_t n) const;
  void rebuild();
  void refresh_delta(std::size_t i);
  void refresh_max();

  const AnalysisParams* params_ = nullptr;
  std::vector<double> x_, y_, r_, theta_;
  std::vector<double> wedge_;  // wedge_[i]: angle from member i to member i+1
  std::vector<double> er_, ex_;
  std::vector<double> d_er_, d_ex_;  // change of sum e_r / sum e_x when member i is removed
  double sum_sq_ = 0, sum_er_ = 0, sum_ex_ = 0, cx_ = 0, cy_ = 0;
  double rmax_ = 0, rmax2_ = 0;
  std::size_t imax_ = 0;
};

}  // namespace onering
