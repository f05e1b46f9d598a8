// Normals across contour slices (slice_normal.hpp).

#include "slice_normal.hpp"

#include "onering/core/parallel_for.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>

namespace onering::method {

namespace {

// The scale of the tests: the mean distance of a point's six nearest.
constexpr std::size_t kSpacingNeighbours = 6;

struct SliceBuffers {
  std::vector<std::uint32_t> idx;
  std::vector<double> d2;
  std::vector<Eigen::Vector3d> near;
  explicit SliceBuffers(std::size_t k) : idx(k), d2(k) { near.reserve(k); }
};

// The mean distance from d of its six nearest (or fewer), the scale of the tests.
double spacing_of(const Eigen::Vector3d& d, std::span<const Eigen::Vector3d> nearest) {
  const std::size_t c = std::min(nearest.size(), kSpacingNeighbours);
  double s = 0;
  for (std::size_t j = 0; j < c; ++j) s += (nearest[j] - d).norm();
  return c == 0 ? 0.0 : s / static_cast<double>(c);
}

// The direction of the line d and its first `count` nearest run along (the largest principal
// axis), when the second principal variance is below p.slice_line_spread of the first.
bool line_through(const Eigen::Vector3d& d, std::span<const Eigen::Vector3d> nearest, std::size_t count,
                  const AnalysisParams& p, Eigen::Vector3d& tangent) {
  if (count < 2 || nearest.size() < count) return false;
  Eigen::Vector3d mean = d;
  for (std::size_t j = 0; j < count; ++j) mean += nearest[j];
  mean /= static_cast<double>(count + 1);
  Eigen::Matrix3d c = (d - mean) * (d - mean).transpose();
  for (std::size_t j = 0; j < count; ++j) c += (nearest[j] - mean) * (nearest[j] - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(c);
  const Eigen::Vector3d w = eig.eigenvalues();  // ascending
  if (!(w(2) > 0) || !(w(1) < p.slice_line_spread * w(2))) return false;
  tangent = eig.eigenvectors().col(2);
  return true;
}

}  // namespace

bool on_one_slice(const Eigen::Vector3d& d, std::span<const Eigen::Vector3d> nearest, const Eigen::Vector3d& n,
                  const AnalysisParams& p) {
  if (p.slice_search_k <= 0) return false;
  const std::size_t c = std::min<std::size_t>(nearest.size(), static_cast<std::size_t>(p.k));
  if (c < 3) return false;
  const double spacing = spacing_of(d, nearest.first(c));
  if (!(spacing > 0)) return false;
  const double tolerance = p.slice_plane_tolerance * spacing;
  for (std::size_t j = 0; j < c; ++j)
    if (!(std::abs((nearest[j] - d).dot(n)) <= tolerance)) return false;
  Eigen::Vector3d tangent;
  return line_through(d, nearest, static_cast<std::size_t>(p.slice_line_k), p, tangent);
}

std::vector<std::uint32_t> fit_slice_normals(const KnnIndex& index, std::span<const Eigen::Vector3d> points,
                                             std::span<const std::uint32_t> candidates,
                                             std::span<Eigen::Vector3d> normals, const AnalysisParams& p,
                                             const RunControl& control) {
  std::vector<std::uint32_t> changed;
  if (p.slice_search_k <= 0 || candidates.empty() || points.size() < 2) return changed;
  const std::size_t kl = std::min<std::size_t>(static_cast<std::size_t>(p.slice_line_k), points.size() - 1);
  const std::size_t ks = std::max(kl, std::min<std::size_t>(static_cast<std::size_t>(p.slice_search_k), points.size() - 1));
  std::vector<std::unique_ptr<SliceBuffers>> buf(static_cast<std::size_t>(thread_count(control)));
  for (auto& b : buf) b = std::make_unique<SliceBuffers>(ks);
  std::vector<std::uint8_t> take(candidates.size(), 0);
  std::vector<Eigen::Vector3d> slice_normal(candidates.size());
  parallel_for(candidates.size(), control, [&](std::size_t s, int t) {
    SliceBuffers& b = *buf[static_cast<std::size_t>(t)];
    const std::uint32_t i = candidates[s];
    const Eigen::Vector3d& d = points[i];
    const Eigen::Vector3d n = normals[i];
    // The nearest, then the farther ones, in one query.
    const std::size_t found = index.neighbours_of(i, ks, b.idx.data(), b.d2.data());
    if (found < kl || kl < 2) return;
    b.near.resize(std::min(found, std::max(kl, kSpacingNeighbours)));
    for (std::size_t j = 0; j < b.near.size(); ++j) b.near[j] = points[b.idx[j]];
    const double spacing = spacing_of(d, b.near);
    if (!(spacing > 0)) return;
    // The nearest run along a line: the slice's curve, not a patch of a plane.
    Eigen::Vector3d tangent;
    if (!line_through(d, b.near, kl, p, tangent)) return;
    // The nearest point on each side of the plane: the slices above and below.
    const double lift = p.slice_lift * spacing;
    Eigen::Vector3d side[2];
    bool have[2] = {false, false};
    for (std::size_t j = 0; j < found && !(have[0] && have[1]); ++j) {
      const Eigen::Vector3d u = points[b.idx[j]] - d;
      const double h = u.dot(n);
      const int sd = h > lift ? 0 : h < -lift ? 1 : -1;
      if (sd < 0 || have[sd]) continue;
      // The strip's step runs across the curve: one mostly along it reaches past the curve's
      // end (the top of a loop, where the next slice continues it), not the slice beside it.
      if (!(std::abs(u.dot(tangent)) <= p.slice_max_along * u.norm())) continue;
      const Eigen::Vector3d m = tangent.cross(sd == 0 ? u : Eigen::Vector3d(-u));
      if (!(m.norm() > 0)) continue;
      side[sd] = m.normalized();
      have[sd] = true;
    }
    if (!have[0] || !have[1] || !(side[0].dot(side[1]) >= p.slice_side_agreement)) return;
    // On the side of the old normal, about which the ring winds counter-clockwise (on a steep
    // strip m . n is small and the side is a convention, as it is for every normal here).
    Eigen::Vector3d m = (side[0] + side[1]).normalized();
    if (m.dot(n) < 0) m = -m;
    slice_normal[s] = m;
    take[s] = 1;
  });
  for (std::size_t s = 0; s < candidates.size(); ++s)
    if (take[s]) {
      normals[candidates[s]] = slice_normal[s];
      changed.push_back(candidates[s]);
    }
  return changed;
}

}  // namespace onering::method
