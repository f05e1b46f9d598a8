// Section 4: the initial, cross-validated (one-ring, normal) pairs. From a start normal, project
// Q, build the dense ring (32 wedges and the points inside), take the ring's normal, and repeat
// until the pair validates (<n, n'> > 0.95 and the ring valid under n'), at most four times.

#include "search_state.hpp"

#include "onering/analysis/normal_from_ring.hpp"

#include <algorithm>

namespace onering::method {

bool find_initial_pairs(SearchState& s, std::span<const Eigen::Vector3d> starts, bool require_no_gap) {
  const AnalysisParams& p = s.params;
  const std::size_t before = s.initial_count;
  for (const Eigen::Vector3d& start : starts) {
    Eigen::Vector3d n = start;
    for (int it = 0; it < p.max_iterations; ++it) {
      {
        const StageTimer timer(s.times, &StageTimes::one_ring);
        s.proj.project(s.ring_nb, n);
        ring_from_projection(s.ring_nb, s.proj, p, s.ring, s.scratch);
      }
      Eigen::Vector3d n2;
      {
        const StageTimer timer(s.times, &StageTimes::normal);
        n2 = normal_from_ring(s.ring_nb, s.proj, s.ring, p);
      }
      if (n2.squaredNorm() == 0) break;
      bool valid = false;
      {
        const StageTimer timer(s.times, &StageTimes::validation);
        if (n2.dot(n) > p.min_normal_dot) {
          s.reproj.project(s.ring_nb, n2);
          valid = ring_is_valid_under(s.ring_nb, s.reproj, s.ring, s.scratch);
        }
      }
      if (valid) {
        // Section 6.1: the extra directions only count when they pass the no-boundary test.
        if (require_no_gap && largest_wedge(s.reproj, s.ring) > p.boundary_wedge_angle) break;
        // A start that converged to a pair already found, or to a normal within refit_dot of one,
        // would repeat its optimisation: it is not kept (section 3 speed-up).
        const auto found = s.initial.begin() + static_cast<std::ptrdiff_t>(s.initial_count);
        const bool known = std::any_of(s.initial.begin(), found, [&](const Candidate& c) {
          return same_members(c.ring, s.ring) || std::abs(c.normal.dot(n2)) >= p.refit_dot;
        });
        if (!known && s.initial_count < s.initial.size()) {
          Candidate& c = s.initial[s.initial_count++];
          c.ring = s.ring;
          c.normal = n2;
          c.gap = s.boundaries && largest_wedge(s.reproj, s.ring) > p.boundary_wedge_angle;
          c.feature = -1;
          consider(s, s.ring, n2, s.reproj);
        }
        break;
      }
      n = n2;
    }
  }
  return s.initial_count > before;
}

}  // namespace onering::method
