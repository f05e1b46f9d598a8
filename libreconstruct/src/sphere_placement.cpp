// The points on the unit sphere: equator, seeded hemispheres, weighted-centre iteration,
// whole-sphere relaxation, fold-overs (sphere_placement.hpp).

#include "onering/reconstruct/sphere_placement.hpp"

#include "onering/core/error.hpp"
#include "onering/core/parallel_for.hpp"

#include <Eigen/Geometry>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseLU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace onering {

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
// The seeding solve (seed_hemisphere): drop tolerance of the incomplete LU, relative residual.
constexpr double kIncompleteLuDropTolerance = 1e-4;
constexpr double kSolveTolerance = 1e-15;

// The weighted centre of each point as a row of weights over other points (CSR, each row sums
// to 1), fixed for the whole placement.
struct CentreWeights {
  std::vector<std::uint32_t> offsets{0}, targets;
  std::vector<double> w;
};

CentreWeights centre_weights(const NeighbourhoodGraph& g, std::span<const Eigen::Vector3d> pos, const PointAnalysis& a,
                             const SpherePlacementParams& p) {
  CentreWeights cw;
  const double max_angle = p.max_fan_angle_deg * std::numbers::pi / 180;
  auto first = [&](std::uint32_t j) { return a.first_of.empty() ? j : a.first_of[j]; };
  for (std::size_t i = 0; i < g.size(); ++i) {
    const std::size_t row = cw.targets.size();
    const auto ring = a.rings.ring(i);
    bool ring_ok = p.weights == SpherePlacementParams::Weights::MeanValue && ring.size() >= 3;
    for (const std::uint32_t j : ring) ring_ok = ring_ok && first(j) != i;
    double ring_total = 0;
    if (ring_ok) {
      // Mean value coordinates of the point in its own one-ring (Floater 2003), with the 3-D
      // angles between consecutive ring neighbours: positive for a ring that winds once about
      // the point, and reproducing its neighbourhood where the placement is locally affine.
      const std::size_t m = ring.size();
      auto half_tan = [&](std::size_t k) {
        const Eigen::Vector3d u = pos[first(ring[k])] - pos[i], v = pos[first(ring[(k + 1) % m])] - pos[i];
        return std::tan(0.5 * std::min(std::atan2(u.cross(v).norm(), u.dot(v)), max_angle));
      };
      for (std::size_t k = 0; k < m; ++k) {
        const std::uint32_t j = first(ring[k]);
        const double len = (pos[j] - pos[i]).norm();
        const double wk = (half_tan((k + m - 1) % m) + half_tan(k)) / std::max(len, 1e-300);
        cw.targets.push_back(j);
        cw.w.push_back(wk);
        ring_total += wk;
      }
    }
    // Every graph neighbour as well: alone (uniform or inverse distance weights), or with a small
    // share beside the ring, so that every point stays connected to the equator.
    const double share = ring_ok ? p.graph_share * ring_total / static_cast<double>(std::max<std::size_t>(g.degree(i), 1)) : 1.0;
    for (std::size_t e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
      const std::uint32_t j = g.targets[e];
      double w = share * (g.mutual[e] ? 1.0 : p.one_sided_weight);
      if (p.weights == SpherePlacementParams::Weights::InverseDistance) {
        const double d = (pos[i] - pos[j]).norm();
        w /= d > 0 ? d : 1.0;
      }
      cw.targets.push_back(j);
      cw.w.push_back(w);
    }
    double total = 0;
    for (std::size_t k = row; k < cw.w.size(); ++k) total += cw.w[k];
    for (std::size_t k = row; k < cw.w.size(); ++k) cw.w[k] = total > 0 ? cw.w[k] / total : 0.0;
    cw.offsets.push_back(static_cast<std::uint32_t>(cw.targets.size()));
  }
  return cw;
}

// The planar embedding of one disk into the unit disk (each point at its weighted centre, the
// band on the rim at its angle), lifted to the hemisphere (z sign `side`) by inverse
// stereographic projection.
void seed_hemisphere(const CentreWeights& cw, const Hemispheres& h, Disk which, std::vector<Eigen::Vector3d>& x) {
  const std::size_t n_all = h.disk.size();
  std::vector<std::uint32_t> unknown(n_all, kNone);
  std::vector<std::uint32_t> points;
  for (std::size_t i = 0; i < n_all; ++i)
    if (h.disk[i] == which && !h.band[i]) {
      unknown[i] = static_cast<std::uint32_t>(points.size());
      points.push_back(static_cast<std::uint32_t>(i));
    }
  if (points.empty()) return;
  const auto n = static_cast<Eigen::Index>(points.size());
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(points.size() * 16);
  Eigen::MatrixX2d rhs = Eigen::MatrixX2d::Zero(n, 2);
  for (Eigen::Index r = 0; r < n; ++r) {
    const std::uint32_t i = points[static_cast<std::size_t>(r)];
    entries.emplace_back(r, r, 1.0);
    for (std::uint32_t k = cw.offsets[i]; k < cw.offsets[i + 1]; ++k) {
      const std::uint32_t j = cw.targets[k];
      if (unknown[j] != kNone)
        entries.emplace_back(r, static_cast<Eigen::Index>(unknown[j]), -cw.w[k]);
      else  // a band point of this disk: on the rim, x and y of its equator position
        rhs.row(r) += cw.w[k] * Eigen::RowVector2d(x[j][0], x[j][1]);
    }
  }
  Eigen::SparseMatrix<double> m(n, n);
  m.setFromTriplets(entries.begin(), entries.end());  // duplicates (ring and graph entries) are summed
  m.makeCompressed();
  // BiCGSTAB with an incomplete LU, to a relative residual of 1e-15: where thin parts crowd,
  // neighbours end up 1e-8 of the mean spacing apart and a looser residual would move them past
  // each other. About 12-16 iterations; half the time of a sparse LU at 200 000 points, the same
  // meshes (docs/reconstruction.md). The LU stays as the fallback should it not converge.
  Eigen::MatrixX2d u;
  Eigen::BiCGSTAB<Eigen::SparseMatrix<double>, Eigen::IncompleteLUT<double>> iterative;
  iterative.preconditioner().setDroptol(kIncompleteLuDropTolerance);
  iterative.setTolerance(kSolveTolerance);
  iterative.compute(m);
  if (iterative.info() == Eigen::Success) u = iterative.solve(rhs);
  if (iterative.info() != Eigen::Success || !u.allFinite()) {
    Eigen::SparseLU<Eigen::SparseMatrix<double>> direct;
    direct.compute(m);
    ONERING_ASSERT(direct.info() == Eigen::Success);  // every disk point reaches the band: non-singular
    u = direct.solve(rhs);
  }
  const double side = which == Disk::North ? 1.0 : -1.0;
  for (Eigen::Index r = 0; r < n; ++r) {
    const double ux = u(r, 0), uy = u(r, 1), r2 = ux * ux + uy * uy;
    Eigen::Vector3d s(2 * ux, 2 * uy, side * (1 - r2));
    s /= 1 + r2;
    x[points[static_cast<std::size_t>(r)]] = std::isfinite(s.squaredNorm()) ? s.normalized() : Eigen::Vector3d(0, 0, side);
  }
}

// One Jacobi sweep of "move to the weighted centre, project onto the sphere" over the points
// with movable[i]; returns the largest move.
double sweep(const CentreWeights& cw, const std::vector<std::uint8_t>& movable, std::vector<Eigen::Vector3d>& x,
             std::vector<Eigen::Vector3d>& next, std::vector<double>& moved, const RunControl& control) {
  next = x;
  moved.assign(x.size(), 0.0);
  RunControl quiet;
  quiet.threads = control.threads;
  parallel_for(x.size(), quiet, [&](std::size_t i, int) {
    if (!movable[i]) return;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (std::uint32_t k = cw.offsets[i]; k < cw.offsets[i + 1]; ++k) c += cw.w[k] * x[cw.targets[k]];
    const double len = c.norm();
    if (!(len > 0) || !std::isfinite(len)) return;  // neighbours cancel: stay
    next[i] = c / len;
    moved[i] = (next[i] - x[i]).norm();
  }, 1024);
  x.swap(next);
  return *std::max_element(moved.begin(), moved.end());
}

// Moves the centroid of the placed points back to the origin and re-projects.
void recentre(const std::vector<std::uint8_t>& placed, std::vector<Eigen::Vector3d>& x) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (placed[i]) c += x[i], ++n;
  if (n == 0) return;
  c /= static_cast<double>(n);
  for (std::size_t i = 0; i < x.size(); ++i)
    if (placed[i]) {
      const Eigen::Vector3d y = x[i] - c;
      if (y.norm() > 0) x[i] = y.normalized();
    }
}

}  // namespace

std::size_t count_foldovers(std::span<const Eigen::Vector3d> x, std::span<const Eigen::Vector3d> pos,
                            const PointAnalysis& a, double max_fan_angle_deg, std::vector<std::uint8_t>* folded,
                            std::size_t* tested) {
  const double min_cos = std::cos(max_fan_angle_deg * std::numbers::pi / 180);
  if (folded) folded->assign(x.size(), 0);
  std::size_t reversed = 0, count = 0;
  auto first = [&](std::uint32_t j) { return a.first_of.empty() ? j : a.first_of[j]; };
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!a.is_distinct(i) || x[i].squaredNorm() == 0) continue;
    const auto ring = a.rings.ring(i);
    if (ring.size() < 3) continue;
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const std::uint32_t b = first(ring[k]), c = first(ring[(k + 1) % ring.size()]);
      if (b == i || c == i || b == c || x[b].squaredNorm() == 0 || x[c].squaredNorm() == 0) continue;
      const Eigen::Vector3d eb = pos[b] - pos[i], ec = pos[c] - pos[i];
      const double lb = eb.norm(), lc = ec.norm();
      if (!(lb > 0 && lc > 0) || eb.dot(ec) < min_cos * lb * lc) continue;  // a gap, not a triangle
      ++count;
      if (x[i].dot(x[b].cross(x[c])) <= 0) {
        ++reversed;
        if (folded) (*folded)[i] = 1;
      }
    }
  }
  if (tested) *tested = count;
  return reversed;
}

SpherePlacement place_on_sphere(const NeighbourhoodGraph& g, std::span<const Eigen::Vector3d> pos,
                                const PointAnalysis& a, const Hemispheres& h, const Equator& eq,
                                const SpherePlacementParams& p, const RunControl& control) {
  const std::size_t n = g.size();
  ONERING_ASSERT(pos.size() == n && a.size() == n && h.disk.size() == n);
  SpherePlacement r;
  r.sphere.assign(n, Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d>& x = r.sphere;
  std::vector<std::uint8_t> placed(n, 0), interior(n, 0);
  std::size_t count = 0;
  for (std::size_t i = 0; i < n; ++i) {
    placed[i] = h.disk[i] != Disk::None;
    interior[i] = placed[i] && !h.band[i];
    count += placed[i];
  }
  const double spacing = std::sqrt(4 * std::numbers::pi / static_cast<double>(std::max<std::size_t>(count, 1)));
  auto report = [&](double f) {
    if (control.progress && !control.progress(f)) throw Cancelled();
  };

  // 1-2. Equator, then the two hemispheres.
  for (std::size_t k = 0; k < eq.order.size(); ++k)
    x[eq.order[k]] = Eigen::Vector3d(std::cos(eq.angle[k]), std::sin(eq.angle[k]), 0);
  const CentreWeights cw = centre_weights(g, pos, a, p);
  // The two disks are independent systems (each writes only its own points): one per thread.
  const Disk disks[] = {Disk::North, Disk::South};
  parallel_for(2, RunControl{std::min(thread_count(control), 2), {}}, [&](std::size_t d, int) { seed_hemisphere(cw, h, disks[d], x); }, 1);
  report(0.3);

  // 3. The weighted-centre iteration with the equator fixed.
  std::vector<Eigen::Vector3d> next;
  std::vector<double> moved;
  for (r.sweeps = 0; r.sweeps < p.max_sweeps;) {
    const double m = sweep(cw, interior, x, next, moved, control) / spacing;
    ++r.sweeps;
    r.last_move = m;
    if (m < p.tolerance) {
      r.converged = true;
      break;
    }
  }
  report(0.6);

  // 4. Whole-sphere relaxation with re-centring.
  for (int s = 0; s < p.relaxation_sweeps; ++s) {
    sweep(cw, placed, x, next, moved, control);
    recentre(placed, x);
  }

  // 5. Orientation and fold-overs.
  std::vector<std::uint8_t> folded;
  r.foldovers_before = count_foldovers(x, pos, a, p.max_fan_angle_deg, &folded, &r.fan_triangles);
  if (2 * r.foldovers_before > r.fan_triangles) {
    for (Eigen::Vector3d& v : x) v.y() = -v.y();
    r.mirrored = true;
    r.foldovers_before = count_foldovers(x, pos, a, p.max_fan_angle_deg, &folded);
  }
  r.foldovers = r.foldovers_before;
  // Untangling: the folded points and their neighbours relaxed alone; a round is kept only
  // when it leaves fewer reversed fan triangles.
  std::vector<std::uint8_t> region(n, 0), trial_folded;
  std::vector<Eigen::Vector3d> saved;
  for (int round = 0; round < p.untangle_rounds && r.foldovers > 0; ++round) {
    std::fill(region.begin(), region.end(), 0);
    for (std::size_t i = 0; i < n; ++i)
      if (folded[i]) {
        region[i] = 1;
        for (const std::uint32_t j : g.neighbours(i)) region[j] = placed[j];
      }
    saved = x;
    sweep(cw, region, x, next, moved, control);
    const std::size_t left = count_foldovers(x, pos, a, p.max_fan_angle_deg, &trial_folded);
    if (left >= r.foldovers) {
      x.swap(saved);
      break;
    }
    r.foldovers = left;
    folded.swap(trial_folded);
  }
  r.folded_points = static_cast<std::size_t>(std::count(folded.begin(), folded.end(), 1));
  report(0.9);

  // How crowded: the nearest graph neighbour on the sphere, smallest over the points.
  double closest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    if (!placed[i]) continue;
    for (const std::uint32_t j : g.neighbours(i)) closest = std::min(closest, (x[i] - x[j]).norm());
  }
  r.min_spacing = std::isfinite(closest) ? closest / spacing : 0.0;
  return r;
}

}  // namespace onering
