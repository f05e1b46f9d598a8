// Section 6.1: a boundary, no valid ring, or a model score above retry_score retries with the
// neighbourhood shrunk (down to k_min) and grown (up to k_max) in steps of k_step of the current
// size. Scores of different neighbourhood sizes do not compare fairly (fewer points always fit
// better), so a retry replaces the result only when it resolves the trigger; sizes are tried
// nearest first, alternating down and up (docs/decisions.md, "Adaptive neighbourhoods").
// The kd-tree query already returned max_neighbours() neighbours.

#include "search_state.hpp"

#include "onering/analysis/local_frame.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace onering::method {

AdaptiveK retry_mode(const AnalysisParams& p) {
  if (p.adaptive_k != AdaptiveK::Auto) return p.adaptive_k;
  return p.features != Features::None ? AdaptiveK::Full : AdaptiveK::Gaps;
}

void retry_with_other_sizes(SearchState& s, const Eigen::Vector3d& d, const std::array<Eigen::Vector3d, 3>& starts,
                            std::size_t k, std::size_t ks, PointResult& r) {
  const AnalysisParams& p = s.params;
  AdaptiveK mode = retry_mode(p);
  // Under noise every size leaves a high noise score and a ragged boundary test: the full
  // retries would try every size and resolve nothing (567 points/s at the referee's fandisk
  // noise_high with --features all, against 6.1k with this cut: docs/decisions.md, "Noise").
  if (mode == AdaptiveK::Full && s.noisy) mode = AdaptiveK::Gaps;
  if (mode == AdaptiveK::Off) return;
  const bool full = mode == AdaptiveK::Full;
  const bool base_gap = s.result_gap;
  // The trigger and its resolution include the no-gap test even when boundaries are not labelled:
  // a smaller k on contour or scan-line data leaves the samples of one planar curve, whose ring
  // is half a ring and whose best plane is the slicing plane (measured: 60-80 degrees off).
  auto needs_retry = [&](const PointResult& x) {
    return x.status != PointStatus::Ok || s.result_gap ||
           (full && (x.shape == ShapeClass::Boundary || x.noise_score > p.retry_score));
  };
  if (!needs_retry(r)) return;
  std::array<std::size_t, 2> next{k, k};  // the last size tried downwards and upwards
  // "Shrinking the neighborhood is helpful where the surface passes close to another piece of
  // surface, and growing the neighborhood helps with bridging sampling gaps": gap-only retries
  // grow only.
  std::array<bool, 2> open{full, true};
  auto advance = [&](std::size_t dir) -> std::size_t {  // 0 = down, 1 = up; 0 when that way is exhausted
    const std::size_t cur = next[dir];
    const auto step = static_cast<std::size_t>(std::max(1.0, std::round(p.k_step * static_cast<double>(cur))));
    if (dir == 0) return cur >= step + static_cast<std::size_t>(p.k_min) ? cur - step : 0;
    const std::size_t top = std::min(static_cast<std::size_t>(p.k_max), s.kept.size());
    return cur < top ? std::min(cur + step, top) : 0;
  };
  int tried = 0;
  for (std::size_t turn = 0; (open[0] || open[1]) && tried < p.max_retries; ++turn) {
    const std::size_t dir = turn % 2;
    if (!open[dir]) continue;
    const std::size_t kk = advance(dir);
    if (kk == 0) {
      open[dir] = false;
      continue;
    }
    next[dir] = kk;
    ++tried;
    const std::size_t kks = std::max<std::size_t>(
        3, static_cast<std::size_t>(
               std::lround(static_cast<double>(ks) * static_cast<double>(kk) / static_cast<double>(k))));
    set_neighbourhoods(s, d, kk, kks);
    // A neighbourhood that is nearly one-dimensional (the samples of one scan line or contour,
    // which a smaller k often leaves) fits a plane trivially: its scores say nothing.
    const Eigen::Vector3d ev = local_variances(s.ring_nb.offset);
    if (!(ev[1] >= p.retry_min_spread * ev[2])) continue;
    search_once(s, starts);
    choose_final(s, starts[0], s.alt);
    s.alt.k_used = static_cast<int>(kk);
    if (!needs_retry(s.alt)) {
      std::swap(r, s.alt);
      s.final_gap = false;
      break;
    }
  }
  s.result_gap = base_gap;
  set_neighbourhoods(s, d, k, ks);
}

}  // namespace onering::method
