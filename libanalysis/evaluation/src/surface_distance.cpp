// Two-way surface distances on area samples (surface_distance.hpp): a bounding-volume hierarchy
// over the triangles (median splits on the longest axis) and exact closest points on triangles
// (Ericson, Real-Time Collision Detection, 5.1.5).

#include "onering/evaluation/surface_distance.hpp"

#include "onering/core/parallel_for.hpp"
#include "onering/core/rng.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

namespace onering::evaluation {

namespace {

Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double den = d1 - d3;
    return den > 0 ? Eigen::Vector3d(a + (d1 / den) * ab) : a;
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double den = d2 - d6;
    return den > 0 ? Eigen::Vector3d(a + (d2 / den) * ac) : a;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double den = (d4 - d3) + (d5 - d6);
    return den > 0 ? Eigen::Vector3d(b + ((d4 - d3) / den) * (c - b)) : b;
  }
  const double sum = va + vb + vc;
  if (!(sum > 0)) {  // degenerate (zero-area) triangle: the nearest of its three edges
    Eigen::Vector3d best = a;
    double best_d = (p - a).squaredNorm();
    for (const auto& [u, v] : {std::pair{&a, &b}, std::pair{&b, &c}, std::pair{&a, &c}}) {
      const Eigen::Vector3d e = *v - *u;
      const double len2 = e.squaredNorm();
      const double t = len2 > 0 ? std::clamp((p - *u).dot(e) / len2, 0.0, 1.0) : 0.0;
      const Eigen::Vector3d q = *u + t * e;
      if ((p - q).squaredNorm() < best_d) best_d = (p - q).squaredNorm(), best = q;
    }
    return best;
  }
  const double v = vb / sum, w = vc / sum;
  return a + ab * v + ac * w;
}

struct Node {
  Eigen::Vector3d lo, hi;
  std::uint32_t first = 0, count = 0;  // a leaf's triangles: order[first .. first + count)
  std::uint32_t left = 0, right = 0;   // children of an inner node (count == 0)
};

double box_distance2(const Node& n, const Eigen::Vector3d& q) {
  const Eigen::Vector3d d = (n.lo - q).cwiseMax(Eigen::Vector3d::Zero()).cwiseMax(q - n.hi);
  return d.squaredNorm();
}

constexpr std::uint32_t kLeafSize = 4;

}  // namespace

struct TriangleDistance::Impl {
  std::vector<std::array<Eigen::Vector3d, 3>> tri;
  std::vector<std::uint32_t> order;
  std::vector<Node> nodes;

  std::uint32_t build(std::uint32_t first, std::uint32_t count, const std::vector<Eigen::Vector3d>& centre) {
    Node n;
    n.lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    n.hi = -n.lo;
    for (std::uint32_t k = first; k < first + count; ++k)
      for (const Eigen::Vector3d& v : tri[order[k]]) {
        n.lo = n.lo.cwiseMin(v);
        n.hi = n.hi.cwiseMax(v);
      }
    const auto id = static_cast<std::uint32_t>(nodes.size());
    nodes.push_back(n);
    if (count <= kLeafSize) {
      nodes[id].first = first;
      nodes[id].count = count;
      return id;
    }
    Eigen::Index axis = 0;
    (n.hi - n.lo).maxCoeff(&axis);
    const auto mid = order.begin() + first + count / 2;
    std::nth_element(order.begin() + first, mid, order.begin() + first + count, [&](std::uint32_t x, std::uint32_t y) {
      return centre[x][axis] < centre[y][axis] || (centre[x][axis] == centre[y][axis] && x < y);
    });
    const std::uint32_t l = build(first, count / 2, centre);
    const std::uint32_t r = build(first + count / 2, count - count / 2, centre);
    nodes[id].left = l;
    nodes[id].right = r;
    return id;
  }

  void nearest(const Eigen::Vector3d& q, std::uint32_t node, double& best2, Eigen::Vector3d& best,
               std::size_t& face) const {
    const Node& n = nodes[node];
    if (n.count > 0) {
      for (std::uint32_t k = n.first; k < n.first + n.count; ++k) {
        const auto& t = tri[order[k]];
        const Eigen::Vector3d c = closest_on_triangle(q, t[0], t[1], t[2]);
        const double d2 = (c - q).squaredNorm();
        if (d2 < best2) best2 = d2, best = c, face = order[k];
      }
      return;
    }
    const double dl = box_distance2(nodes[n.left], q), dr = box_distance2(nodes[n.right], q);
    const std::uint32_t first = dl <= dr ? n.left : n.right, second = dl <= dr ? n.right : n.left;
    if (std::min(dl, dr) < best2) nearest(q, first, best2, best, face);
    if (std::max(dl, dr) < best2) nearest(q, second, best2, best, face);
  }
};

TriangleDistance::TriangleDistance(const TriangleSoup& soup) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.tri.reserve(soup.faces.size());
  std::vector<Eigen::Vector3d> centre;
  centre.reserve(soup.faces.size());
  for (const auto& f : soup.faces) {
    m.tri.push_back({soup.positions[f[0]], soup.positions[f[1]], soup.positions[f[2]]});
    centre.push_back((m.tri.back()[0] + m.tri.back()[1] + m.tri.back()[2]) / 3.0);
  }
  m.order.resize(m.tri.size());
  std::iota(m.order.begin(), m.order.end(), 0u);
  if (!m.tri.empty()) m.build(0, static_cast<std::uint32_t>(m.tri.size()), centre);
}

TriangleDistance::~TriangleDistance() = default;
TriangleDistance::TriangleDistance(TriangleDistance&&) noexcept = default;
TriangleDistance& TriangleDistance::operator=(TriangleDistance&&) noexcept = default;

Eigen::Vector3d TriangleDistance::closest(const Eigen::Vector3d& q, std::size_t* face) const {
  double best2 = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  std::size_t f = 0;
  if (!impl_->nodes.empty()) impl_->nearest(q, 0, best2, best, f);
  if (face) *face = f;
  return best;
}

double TriangleDistance::distance(const Eigen::Vector3d& q) const {
  if (impl_->nodes.empty()) return std::numeric_limits<double>::infinity();
  return (closest(q) - q).norm();
}

std::vector<Eigen::Vector3d> area_samples(const TriangleSoup& soup, std::size_t n, std::uint64_t seed,
                                          std::vector<std::uint32_t>* face_of) {
  std::vector<double> cdf(soup.faces.size());
  double total = 0;
  for (std::size_t f = 0; f < soup.faces.size(); ++f) {
    const auto& t = soup.faces[f];
    total += 0.5 * (soup.positions[t[1]] - soup.positions[t[0]]).cross(soup.positions[t[2]] - soup.positions[t[0]]).norm();
    cdf[f] = total;
  }
  std::vector<Eigen::Vector3d> out;
  if (face_of) face_of->clear();
  if (!(total > 0)) return out;
  out.reserve(n);
  Rng rng(splitmix64(seed ^ 0x73616d706c6573ULL));
  for (std::size_t i = 0; i < n; ++i) {
    const double u = rng.uniform() * total;
    const auto f = static_cast<std::size_t>(std::upper_bound(cdf.begin(), cdf.end(), u) - cdf.begin());
    const auto& t = soup.faces[std::min(f, cdf.size() - 1)];
    double r1 = rng.uniform(), r2 = rng.uniform();
    if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;
    const Eigen::Vector3d& a = soup.positions[t[0]];
    out.push_back(a + r1 * (soup.positions[t[1]] - a) + r2 * (soup.positions[t[2]] - a));
    if (face_of) face_of->push_back(static_cast<std::uint32_t>(std::min(f, cdf.size() - 1)));
  }
  return out;
}

namespace {
OneWayDistance one_way(const std::vector<Eigen::Vector3d>& samples, const TriangleDistance& target) {
  std::vector<double> d(samples.size());
  parallel_for(samples.size(), {}, [&](std::size_t i, int) { d[i] = target.distance(samples[i]); });
  OneWayDistance r;
  r.samples = samples.size();
  if (samples.empty()) return r;
  double sum = 0, sum2 = 0;
  for (const double x : d) {
    sum += x;
    sum2 += x * x;
    r.max = std::max(r.max, x);
  }
  r.mean = sum / static_cast<double>(d.size());
  r.rms = std::sqrt(sum2 / static_cast<double>(d.size()));
  return r;
}
}  // namespace

TwoWayDistance two_way_distance(const TriangleSoup& output, const TriangleSoup& truth, std::size_t samples,
                                std::uint64_t seed) {
  const TriangleDistance to_truth(truth), to_output(output);
  TwoWayDistance r;
  r.to_truth = one_way(area_samples(output, samples, seed), to_truth);
  r.from_truth = one_way(area_samples(truth, samples, seed + 1), to_output);
  return r;
}

double bounding_box_diagonal(std::span<const Eigen::Vector3d> points) {
  if (points.empty()) return 0;
  Eigen::Vector3d lo = points.front(), hi = points.front();
  for (const Eigen::Vector3d& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

}  // namespace onering::evaluation
