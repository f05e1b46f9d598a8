#include "onering/analysis/feature_models.hpp"

#include "detail/fast_math.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace onering {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr int kAssignRounds = 3;  // assign <-> fit rounds (the seeds are wedge planes through d)
constexpr int kMinOwnPoints = 2;  // points of Q on a plane and on no other (d not counted)

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return detail::fast_atan2(a.cross(b).norm(), a.dot(b));
}
}  // namespace

FeatureFit fit_feature(const Neighbourhood& q, std::span<const Eigen::Vector3d> seeds, const AnalysisParams& params) {
  FeatureFit fit;
  const std::size_t planes = seeds.size();
  if (planes < 2 || planes > 3 || q.size() == 0 || !(q.mean_distance > 0)) return fit;
  fit.kind = planes == 2 ? ShapeClass::Edge : ShapeClass::Corner;
  const double la = q.mean_distance;
  const double near = params.near_plane_fraction * la;  // eq. 8
  // Three points fit a plane exactly, so a face of d and two more scores 0 in eq. 10 whatever the
  // surface does there, and one of d and three has a single degree of freedom to show it: a row
  // of samples through d, a contour slice (edge_face_min_points, corner_face_min_points).
  const int min_points = planes == 2 ? params.edge_face_min_points : params.corner_face_min_points;
  std::array<Eigen::Vector3d, 3> n{};
  std::array<double, 3> off{};
  for (std::size_t p = 0; p < planes; ++p) n[p] = seeds[p];
  // the plane nearest to v, and v's distance to every plane
  auto nearest_plane = [&](const Eigen::Vector3d& v, std::array<double, 3>& dist) {
    std::size_t best = 0;
    for (std::size_t p = 0; p < planes; ++p) {
      dist[p] = std::abs(n[p].dot(v) - off[p]);
      if (dist[p] < dist[best]) best = p;
    }
    return best;
  };
  std::array<int, 3> count{};
  for (int round = 0; round < kAssignRounds; ++round) {
    // weighted scatter of each plane's points, d (the origin, weight 1) included in every plane
    std::array<Eigen::Matrix3d, 3> s{};
    std::array<Eigen::Vector3d, 3> sum{};
    std::array<double, 3> sw{};
    for (std::size_t p = 0; p < planes; ++p) {
      s[p].setZero();
      sum[p].setZero();
      sw[p] = 1;
      count[p] = 0;
    }
    for (std::size_t j = 0; j < q.size(); ++j) {
      const Eigen::Vector3d& v = q.offset[j];
      std::array<double, 3> dist{};
      const std::size_t best = nearest_plane(v, dist);
      // Both planes when within the eq. 8 distance (section 6). Such shared points sit up to that
      // distance off the plane they do not lie on and tilt its fit, so once the first round has
      // brought the planes close, the shared band narrows to a quarter (docs/decisions.md).
      const double band = round == 0 ? near : 0.25 * near;
      for (std::size_t p = 0; p < planes; ++p) {
        if (p != best && dist[p] >= band) continue;
        const double w = q.weight[j];
        s[p].noalias() += w * v * v.transpose();
        sum[p] += w * v;
        sw[p] += w;
        ++count[p];
      }
    }
    for (std::size_t p = 0; p < planes; ++p) {
      if (count[p] < min_points) return FeatureFit{};
      const Eigen::Vector3d c = sum[p] / sw[p];
      const Eigen::Matrix3d cov = s[p] / sw[p] - c * c.transpose();
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
      Eigen::Vector3d m = eig.eigenvectors().col(0);
      if (m.dot(seeds[p]) < 0) m = -m;  // oriented like its seed wedge (section 6)
      n[p] = m;
      off[p] = m.dot(c);
    }
  }
  // Every plane needs points of its own (nearer to it than the eq. 8 distance and farther from
  // the others): a plane seeded by a wedge across the crease of an edge collects only shared
  // points, and three planes would then explain two faces.
  // "Farther" is also farther than the plane's own scatter: under noise a row of samples lying
  // across both faces of an edge (a scan line, a contour, the last row of a grid) fits a third
  // plane exactly while sitting within the noise of the two faces, and would make the edge a corner.
  std::array<double, 3> spread{}, scatter{}, scatter_w{}, dist{};
  for (std::size_t j = 0; j < q.size(); ++j) {
    const std::size_t best = nearest_plane(q.offset[j], dist);
    scatter[best] += q.weight[j] * dist[best] * dist[best];
    scatter_w[best] += q.weight[j];
  }
  for (std::size_t p = 0; p < planes; ++p)
    spread[p] = std::max(
        near, scatter_w[p] > 0 ? params.feature_own_spread * std::sqrt(scatter[p] / scatter_w[p]) : 0.0);
  std::array<int, 3> own{};
  for (const Eigen::Vector3d& v : q.offset) {
    const std::size_t best = nearest_plane(v, dist);
    int close = 0;
    for (std::size_t p = 0; p < planes; ++p) close += dist[p] < (p == best ? near : spread[p]);
    if (close <= 1 && dist[best] < near) ++own[best];
  }
  for (std::size_t p = 0; p < planes; ++p)
    if (own[p] < kMinOwnPoints) return FeatureFit{};
  // scores: eq. 10's plane fits, eq. 11's angle, distance and height terms
  double weighted = 0;
  int total = 0;
  Eigen::Vector3d avg = Eigen::Vector3d::Zero();
  for (std::size_t p = 0; p < planes; ++p) {
    double r2 = off[p] * off[p], sw = 1;  // d's residual
    for (std::size_t j = 0; j < q.size(); ++j) {
      const double e = n[p].dot(q.offset[j]) - off[p];
      if (std::abs(e) >= 0.25 * near && [&] {
            for (std::size_t o = 0; o < planes; ++o)
              if (o != p && std::abs(n[o].dot(q.offset[j]) - off[o]) < std::abs(e)) return true;
            return false;
          }())
        continue;  // nearer to another plane and not within the eq. 8 distance of this one
      r2 += q.weight[j] * e * e;
      sw += q.weight[j];
    }
    fit.planes[p].normal = n[p];
    fit.planes[p].offset = off[p];
    fit.planes[p].fit_score = std::sqrt(r2 / sw) / la;
    fit.planes[p].count = count[p];
    weighted += count[p] * fit.planes[p].fit_score;
    total += count[p];
    avg += n[p];
  }
  fit.plane_count = static_cast<int>(planes);
  fit.plane_residual = weighted / total;
  fit.normal = avg.normalized();
  double angle_term = 0, mean_angle = 0;
  int pairs = 0;
  fit.min_plane_angle = kPi;
  for (std::size_t a = 0; a < planes; ++a)
    for (std::size_t b = a + 1; b < planes; ++b) {
      const double alpha = angle_between(n[a], n[b]);
      angle_term += std::pow((alpha - kPi / 2) / (kPi / 2), 2);
      mean_angle += alpha;
      fit.min_plane_angle = std::min(fit.min_plane_angle, alpha);
      ++pairs;
    }
  angle_term /= pairs;
  mean_angle /= pairs;
  fit.dihedral = kPi - mean_angle;
  double dist_term = 0, nearest = std::numeric_limits<double>::infinity();
  for (std::size_t p = 0; p < planes; ++p) {
    dist_term += std::abs(off[p]) / la;
    nearest = std::min(nearest, std::abs(off[p]));
  }
  dist_term /= static_cast<double>(planes);
  // d lies on the plane nearest to it and on every plane about as near (within feature_on_fraction
  // of l_a): on a face near the edge that is the face alone, on the edge itself both planes.
  // Where the planes fit to within noise, d's distance to them is noise too, and "about as near"
  // is within feature_on_spread times the plane's RMS residual: at a noisy corner d otherwise lies
  // on one or two of the three faces, and the reported normal is 35-55 degrees off.
  fit.noisy = fit.plane_residual > params.feature_noise_floor &&
              residual_trend_ratio(q, fit, params) < params.feature_trend_ratio;
  auto on_tolerance = [&](std::size_t p) {
    const double tol = params.feature_on_fraction * la;
    return fit.noisy ? std::max(tol, params.feature_on_spread * fit.planes[p].fit_score * la) : tol;
  };
  for (std::size_t p = 0; p < planes; ++p)
    if (std::abs(off[p]) <= nearest + on_tolerance(p)) fit.planes_of_d |= 1u << p;
  // eq. 9: points above the tangent plane; an edge seen from its concave side is the same edge
  // seen from the other side, so both orientations are tried and the normal points to the convex one.
  double above = 0, below = 0;
  for (const Eigen::Vector3d& v : q.offset) {
    const double l = fit.normal.dot(v) / la;
    above += std::max(0.0, l - params.edge_below_margin);
    below += std::max(0.0, -l - params.edge_below_margin);
  }
  if (below < above) {
    for (std::size_t p = 0; p < planes; ++p) {
      fit.planes[p].normal = -fit.planes[p].normal;
      fit.planes[p].offset = -fit.planes[p].offset;
    }
    fit.normal = -fit.normal;
  }
  const double h = std::min(above, below);
  fit.score = params.edge_fit_weight * fit.plane_residual + params.edge_shape_weight * (angle_term + dist_term + h);
  return fit;
}

double residual_trend_ratio(const Neighbourhood& q, const FeatureFit& fit, const AnalysisParams& params) {
  constexpr int kMinPoints = 7;      // 6 coefficients and a degree of freedom left
  constexpr int kOwnTestPoints = 9;  // enough for a test of each plane on its own
  constexpr int kRmsPoints = 4;      // a plane's 3 coefficients and a degree of freedom: an RMS
  constexpr double kTrend = std::numeric_limits<double>::infinity();
  const auto planes = static_cast<std::size_t>(fit.plane_count);
  if (planes == 0) return kTrend;
  const double la = q.mean_distance;
  double least_rms = kTrend, most_rms = 0, trend = 0, rest = 0, worst = 0;
  int dof = 0, tested = 0, fewest = std::numeric_limits<int>::max();
  for (std::size_t p = 0; p < planes; ++p) {
    const Eigen::Vector3d& n = fit.planes[p].normal;
    const Eigen::Vector3d t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
    double rr = 0, sw = 0;
    int m = 0;
    for (std::size_t j = 0; j < q.size(); ++j) {
      const Eigen::Vector3d& v = q.offset[j];
      const double e = n.dot(v) - fit.planes[p].offset;
      bool nearest = true;
      for (std::size_t o = 0; o < planes && nearest; ++o)
        nearest = o == p || std::abs(fit.planes[o].normal.dot(v) - fit.planes[o].offset) >= std::abs(e);
      if (!nearest) continue;
      const double u = t1.dot(v), w = t2.dot(v), wt = q.weight[j];
      const Eigen::Matrix<double, 6, 1> x(1, u, w, u * u, u * w, w * w);
      a.noalias() += wt * x * x.transpose();
      b += wt * e * x;
      rr += wt * e * e;
      sw += wt;
      ++m;
    }
    if (m < kRmsPoints) return kTrend;
    // Residual sums of squares of the nested least-squares fits: rr - b' a^-1 b.
    const Eigen::Matrix3d a3 = a.topLeftCorner<3, 3>();
    const Eigen::Vector3d b3 = b.head<3>();
    const double linear = std::max(0.0, rr - b3.dot(a3.ldlt().solve(b3)));
    if (!(linear > 1e-24 * la * la)) return kTrend;
    // Per degree of freedom (m - 3 after the plane's own three coefficients), so that faces of 4
    // and of 12 points compare: without it a small face's RMS is low by sqrt((m - 3) / m).
    const double rms = std::sqrt(linear / sw * m / (m - 3));
    least_rms = std::min(least_rms, rms);
    most_rms = std::max(most_rms, rms);
    fewest = std::min(fewest, m);
    // A plane of 4-6 points (a corner's third face, often) has too few for a quadratic, but its
    // RMS still takes part in the equal-noise test below; the trend is tested on the others.
    if (m < kMinPoints) continue;
    const double quadratic = std::clamp(rr - b.dot(a.ldlt().solve(b)), 0.0, linear);
    if (!(quadratic > 0)) return kTrend;
    trend += linear - quadratic;
    rest += quadratic;
    dof += m - 6;
    ++tested;
    if (m >= kOwnTestPoints) worst = std::max(worst, ((linear - quadratic) / 3) / (quadratic / (m - 6)));
  }
  // Noise is the same on every face; a plane that collects another face's points is not.
  if (most_rms > params.feature_noise_rms_ratio * least_rms || dof < 3) return kTrend;
  // Each plane on its own where each has the points for it; pooled over the tested planes
  // otherwise (a corner of 24 neighbours has about 8 a plane).
  if (fewest >= kOwnTestPoints) return worst;
  return (trend / (3 * static_cast<double>(tested))) / (rest / dof);
}

Eigen::Vector3d FeatureFit::reported_normal() const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int p = 0; p < plane_count; ++p)
    if (planes_of_d & (1u << p)) sum += planes[static_cast<std::size_t>(p)].normal;
  return sum.squaredNorm() > 0 ? Eigen::Vector3d(sum.normalized()) : normal;
}

void wedge_normals(const Neighbourhood& q, const TangentProjection& proj, const RingMembers& ring,
                   std::vector<Eigen::Vector3d>& out) {
  const std::size_t m = ring.size();
  out.resize(m);
  for (std::size_t i = 0; i < m; ++i) {
    const auto a = static_cast<std::size_t>(ring[i]), b = static_cast<std::size_t>(ring[(i + 1) % m]);
    out[i].setZero();
    if (m < 3 || ccw_angle(proj.angle[a], proj.angle[b]) >= kPi) continue;
    const Eigen::Vector3d c = q.offset[a].cross(q.offset[b]);
    const double len = c.norm();
    if (len > 0) out[i] = c / len;
  }
}

bool wedges_match_planes(std::span<const Eigen::Vector3d> wedge_normal, const FeatureFit& fit,
                         const AnalysisParams& params) {
  if (!fit.fitted()) return false;
  const auto planes = static_cast<std::size_t>(fit.plane_count);
  // The fitted planes may have been flipped to the convex side; the wedges keep the ring's
  // orientation, so compare without sign.
  int first = -1, prev = -1, runs = 0;
  std::array<bool, 3> seen{};
  for (const Eigen::Vector3d& w : wedge_normal) {
    if (w.squaredNorm() == 0) continue;  // a gap
    std::size_t best = 0;
    double best_dot = -1;
    for (std::size_t p = 0; p < planes; ++p) {
      const double d = std::abs(w.dot(fit.planes[p].normal));
      if (d > best_dot) {
        best_dot = d;
        best = p;
      }
    }
    if (angle_between(w, best_dot == w.dot(fit.planes[best].normal) ? fit.planes[best].normal
                                                                    : Eigen::Vector3d(-fit.planes[best].normal)) >
        params.edge_min_angle)
      return false;  // a wedge that is close to no plane
    seen[best] = true;
    const int label = static_cast<int>(best);
    if (first < 0) first = label;
    if (label != prev) ++runs;
    prev = label;
  }
  if (prev >= 0 && prev == first && runs > 1) --runs;  // the walk is cyclic
  for (std::size_t p = 0; p < planes; ++p)
    if (!seen[p]) return false;
  return runs <= fit.plane_count;
}

double largest_wedge(const TangentProjection& proj, const RingMembers& ring) {
  const std::size_t m = ring.size();
  if (m < 2) return 2 * kPi;
  double w = 0;
  for (std::size_t i = 0; i < m; ++i)
    w = std::max(w, ccw_angle(proj.angle[static_cast<std::size_t>(ring[i])],
                              proj.angle[static_cast<std::size_t>(ring[(i + 1) % m])]));
  return w;
}

}  // namespace onering
