#include "onering/analysis/one_ring.hpp"

#include "onering/analysis/normal_from_ring.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace onering {

namespace {
constexpr double kTwoPi = 2 * std::numbers::pi;

// Strictly inside the fan triangle (0, a, b), given that q lies angularly between a and b and the
// wedge is narrower than pi: q is on the origin's side of the edge a->b, beyond a tolerance that
// makes points on the edge (collinear grid neighbours) count as "on" the ring.
bool inside_wedge(double ax, double ay, double bx, double by, double qx, double qy, double tol) {
  const double ex = bx - ax, ey = by - ay;
  const double cross = ex * (qy - ay) - ey * (qx - ax);
  return cross > tol * std::sqrt(ex * ex + ey * ey);
}

// Position in `ring` (sorted by angle, ascending) of the member that starts the wedge holding angle t.
std::size_t wedge_start(const TangentProjection& proj, const RingMembers& ring, double t) {
  // last member with angle <= t; before the first one, the wrapping wedge (last -> first)
  std::size_t lo = 0, hi = ring.size();
  while (lo < hi) {
    const std::size_t mid = (lo + hi) / 2;
    if (proj.angle[static_cast<std::size_t>(ring[mid])] <= t)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo == 0 ? ring.size() - 1 : lo - 1;
}

// True when q (index j) lies strictly inside the fan of `ring` (sorted by angle) under proj.
bool inside_ring(const TangentProjection& proj, const RingMembers& ring, std::size_t j, double tol) {
  const std::size_t m = ring.size();
  if (m < 2) return false;
  const std::size_t s = wedge_start(proj, ring, proj.angle[j]);
  const auto a = static_cast<std::size_t>(ring[s]);
  const auto b = static_cast<std::size_t>(ring[(s + 1) % m]);
  if (ccw_angle(proj.angle[a], proj.angle[b]) >= std::numbers::pi) return false;  // a gap: no triangle
  return inside_wedge(proj.x[a], proj.y[a], proj.x[b], proj.y[b], proj.x[j], proj.y[j], tol);
}

// Membership of Q's points in a ring: a bit mask when Q has at most 64 points (the default k of
// 25 and the retries' 50), else a search of the ring (rings are small).
class RingMembership {
 public:
  RingMembership(const RingMembers& ring, std::size_t k) : ring_(ring), use_mask_(k <= 64) {
    if (use_mask_)
      for (const int j : ring) mask_ |= std::uint64_t{1} << static_cast<unsigned>(j);
  }
  [[nodiscard]] bool contains(std::size_t j) const {
    return use_mask_ ? ((mask_ >> j) & 1u) != 0
                     : std::find(ring_.begin(), ring_.end(), static_cast<int>(j)) != ring_.end();
  }

 private:
  const RingMembers& ring_;
  bool use_mask_;
  std::uint64_t mask_ = 0;
};
}  // namespace

bool same_members(const RingMembers& a, const RingMembers& b) {
  if (a.size() != b.size()) return false;
  for (const int x : a)  // rings are small: a linear search beats sorting copies
    if (std::find(b.begin(), b.end(), x) == b.end()) return false;
  return true;
}

double ccw_angle(double a, double b) {
  // a, b in [-pi, pi]: one correction suffices
  const double d = b - a;
  return d > 0 ? (d > kTwoPi ? d - kTwoPi : d) : d + kTwoPi;
}

void order_by_angle(const TangentProjection& proj, RingMembers& ring) {
  std::sort(ring.begin(), ring.end(), [&](int a, int b) {
    const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
    if (proj.angle[ua] != proj.angle[ub]) return proj.angle[ua] < proj.angle[ub];
    if (proj.radius[ua] != proj.radius[ub]) return proj.radius[ua] < proj.radius[ub];
    return a < b;
  });
}

void ring_from_projection(const Neighbourhood& q, const TangentProjection& proj, const AnalysisParams& params,
                          RingMembers& ring, std::vector<int>& scratch) {
  const std::size_t k = q.size();
  const auto wedges = static_cast<std::size_t>(params.wedges);
  const bool planar = params.wedge_distance == WedgeDistance::Planar;
  // scratch[0..wedges): winner of each wedge (-1 = empty)
  scratch.assign(wedges, -1);
  const double wedge_width = kTwoPi / static_cast<double>(wedges);
  for (std::size_t j = 0; j < k; ++j) {
    if (proj.at_origin(j, q)) continue;
    auto w = static_cast<std::size_t>(std::floor((proj.angle[j] + std::numbers::pi) / wedge_width));
    if (w >= wedges) w = wedges - 1;
    int& best = scratch[w];
    const double dj = planar ? proj.radius[j] : q.distance[j];
    if (best < 0) {
      best = static_cast<int>(j);
      continue;
    }
    const auto b = static_cast<std::size_t>(best);
    const double db = planar ? proj.radius[b] : q.distance[b];
    if (dj < db) best = static_cast<int>(j);
  }
  ring.clear();
  for (std::size_t w = 0; w < wedges; ++w)
    if (scratch[w] >= 0) ring.push_back(scratch[w]);
  // Wedges are in angle order, so the ring already is. Add the points that fall inside (fig. 3c).
  // Every added point lies inside the old fan, so the new fan is contained in the old one: points
  // outside before stay outside, and one pass suffices.
  const double tol = 1e-9 * q.mean_distance;
  scratch.clear();  // now: points to insert
  if (ring.size() >= 3) {
    const RingMembership in_ring(ring, k);
    for (std::size_t j = 0; j < k; ++j) {
      if (proj.at_origin(j, q)) continue;
      if (in_ring.contains(j)) continue;
      if (inside_ring(proj, ring, j, tol)) scratch.push_back(static_cast<int>(j));
    }
  }
  if (!scratch.empty()) {
    ring.insert(ring.end(), scratch.begin(), scratch.end());
    order_by_angle(proj, ring);
  }
}

bool ring_is_valid_under(const Neighbourhood& q, const TangentProjection& proj, const RingMembers& ring,
                         std::vector<int>& scratch) {
  const std::size_t m = ring.size();
  if (m < 3) return false;
  // (b) winding: the counter-clockwise turns between consecutive members add up to one full turn.
  double total = 0;
  std::size_t first = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const auto a = static_cast<std::size_t>(ring[i]);
    if (proj.at_origin(a, q)) return false;
    total += ccw_angle(proj.angle[a], proj.angle[static_cast<std::size_t>(ring[(i + 1) % m])]);
    if (proj.angle[a] < proj.angle[static_cast<std::size_t>(ring[first])]) first = i;
  }
  if (std::abs(total - kTwoPi) > 1e-9) return false;
  // The cycle, started at its smallest angle, is sorted by angle: the wedge search needs that.
  scratch.resize(m);
  for (std::size_t i = 0; i < m; ++i) scratch[i] = ring[(first + i) % m];
  // (c) containment
  const double tol = 1e-9 * q.mean_distance;
  const std::size_t k = q.size();
  const RingMembership in_ring(ring, k);
  for (std::size_t j = 0; j < k; ++j) {
    if (in_ring.contains(j)) continue;
    if (proj.at_origin(j, q)) return false;
    if (inside_ring(proj, scratch, j, tol)) return false;
  }
  return true;
}

bool validate_ring(const Neighbourhood& q, const TangentProjection& proj, const RingMembers& ring,
                   const AnalysisParams& params, Eigen::Vector3d& normal, TangentProjection& reprojected,
                   std::vector<int>& scratch) {
  const Eigen::Vector3d n = normal_from_ring(q, proj, ring, params);
  if (n.squaredNorm() == 0) return false;
  if (n.dot(proj.normal) <= params.min_normal_dot) return false;
  reprojected.project(q, n);
  if (!ring_is_valid_under(q, reprojected, ring, scratch)) return false;
  normal = n;
  return true;
}

}  // namespace onering
