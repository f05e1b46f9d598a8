#include "onering/analysis/ring_score.hpp"

#include "detail/fast_math.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace onering {

namespace {
constexpr double kPi = std::numbers::pi;

// The ring with position `skip` left out, as a view: i-th member and its neighbours.
struct RingView {
  const RingMembers& ring;
  int skip;
  [[nodiscard]] std::size_t size() const { return ring.size() - (skip >= 0 ? 1 : 0); }
  [[nodiscard]] std::size_t operator[](std::size_t i) const {
    const std::size_t n = size();
    i %= n;
    if (skip >= 0 && i >= static_cast<std::size_t>(skip)) ++i;
    return static_cast<std::size_t>(ring[i]);
  }
};

RingScoreTerms score(const TangentProjection& p, const RingView& r, const AnalysisParams& params) {
  RingScoreTerms t;
  const std::size_t n = r.size();
  if (n < 3) {
    t.total = t.angle = 1e9;
    return t;
  }
  const double mean_angle =
      params.angle_reference == AngleReference::Hexagonal ? kPi / 3 : 2 * kPi / static_cast<double>(n);
  double ea = 0, er = 0, ex = 0, cx = 0, cy = 0, rmax = 0;
  // Rolling window over (previous, current, next) members.
  std::size_t prev = r[n - 1], cur = r[0];
  double a_prev = ccw_angle(p.angle[prev], p.angle[cur]);  // wedge (i-1, i)
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t next = r[i + 1];
    const double a_next = ccw_angle(p.angle[cur], p.angle[next]);  // wedge (i, i+1) = alpha_i
    // eq. 1
    const double da = (a_next - mean_angle) / mean_angle;
    ea += da * da;
    // eq. 2: r_i against the radius interpolated at its angle between its neighbours
    // (weights by the opposite wedge; the printed 1/2 dropped, docs/decisions.md).
    const double rp = p.radius[prev], rc = p.radius[cur], rn = p.radius[next];
    const double predicted = (a_next * rp + a_prev * rn) / (a_prev + a_next);
    const double dr = (rc - predicted) / (rp + rc + rn);
    er += dr * dr;
    // eq. 4: interior angle beta at the current vertex; reflex when the boundary turns clockwise.
    const double e1x = p.x[cur] - p.x[prev], e1y = p.y[cur] - p.y[prev];
    const double e2x = p.x[next] - p.x[cur], e2y = p.y[next] - p.y[cur];
    const double cross = e1x * e2y - e1y * e2x;
    if (cross < 0) {
      const double turn = detail::fast_atan2(cross, e1x * e2x + e1y * e2y);  // in (-pi, 0)
      const double beta = kPi - turn;                                        // > pi
      ex += params.convexity == ConvexityTerm::Printed ? beta * beta / kPi : (beta - kPi) / kPi;
    }
    cx += p.x[cur];
    cy += p.y[cur];
    rmax = std::max(rmax, rc);
    prev = cur;
    cur = next;
    a_prev = a_next;
  }
  const double inv_n = 1.0 / static_cast<double>(n);
  t.angle = ea * inv_n;
  t.radius = er * inv_n;
  t.centre = rmax > 0 ? std::sqrt(cx * cx + cy * cy) * inv_n / rmax : 0.0;  // eq. 3
  t.convexity = ex;
  t.total = t.convexity + (t.centre + t.angle + t.radius) / 3.0;  // eq. 5
  return t;
}
}  // namespace

RingScoreTerms ring_score(const TangentProjection& proj, const RingMembers& ring, const AnalysisParams& params) {
  return score(proj, RingView{ring, -1}, params);
}

double ring_score_without(const TangentProjection& proj, const RingMembers& ring, int skip,
                          const AnalysisParams& params) {
  return score(proj, RingView{ring, skip}, params).total;
}

}  // namespace onering

namespace onering {

namespace {
inline std::size_t wrap_prev(std::size_t i, std::size_t n) { return i == 0 ? n - 1 : i - 1; }
inline std::size_t wrap_next(std::size_t i, std::size_t n) { return i + 1 == n ? 0 : i + 1; }
}  // namespace

void unfold_ring(const Neighbourhood& q, const RingMembers& ring, TangentProjection& out) {
  const std::size_t k = q.size(), m = ring.size();
  out.x.assign(k, 0);
  out.y.assign(k, 0);
  out.height.assign(k, 0);
  out.radius.assign(k, 0);
  out.angle.assign(k, 0);
  double total = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const Eigen::Vector3d& a = q.offset[static_cast<std::size_t>(ring[i])];
    const Eigen::Vector3d& b = q.offset[static_cast<std::size_t>(ring[(i + 1) % m])];
    total += detail::fast_atan2(a.cross(b).norm(), a.dot(b));
  }
  if (!(total > 0)) return;
  const double scale = 2 * kPi / total;
  double theta = -kPi;
  for (std::size_t i = 0; i < m; ++i) {
    const auto j = static_cast<std::size_t>(ring[i]);
    const double r = q.distance[j];
    out.radius[j] = r;
    out.angle[j] = theta;
    out.x[j] = r * std::cos(theta);
    out.y[j] = r * std::sin(theta);
    const Eigen::Vector3d& a = q.offset[j];
    const Eigen::Vector3d& b = q.offset[static_cast<std::size_t>(ring[(i + 1) % m])];
    theta += scale * detail::fast_atan2(a.cross(b).norm(), a.dot(b));
  }
}

}  // namespace onering
