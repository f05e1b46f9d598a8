// Step 1 of the orientation: every graph edge (i, j) votes "same sign" or "opposite" by
// n_i . n_j, by whether each point lies on the same side of the other's tangent plane
// (convexity), and, when both rings hold the edge, by the rings' winding around it; weighted by
// the points' confidence.

#include "state.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>

namespace onering::detail {

namespace {

// Position of x in ring r, or -1.
int position(std::span<const std::uint32_t> r, std::uint32_t x) {
  for (std::size_t k = 0; k < r.size(); ++k)
    if (r[k] == x) return static_cast<int>(k);
  return -1;
}

// The winding vote of edge (i, j): +1 when the two rings wind the same way around it, -1 when
// opposite, 0 when it cannot tell (one-sided edge, too small rings). Where the rings agree, the
// point after j in i's ring comes just before i in j's ring, and the point before j just after i.
double winding_vote(const OneRings& rings, std::uint32_t i, std::uint32_t j) {
  const auto ri = rings.ring(i), rj = rings.ring(j);
  if (ri.size() < 3 || rj.size() < 3) return 0;
  const int pj = position(ri, j), pi = position(rj, i);
  if (pj < 0 || pi < 0) return 0;
  const std::size_t ni = ri.size(), nj = rj.size();
  const std::uint32_t after_j = ri[(static_cast<std::size_t>(pj) + 1) % ni];
  const std::uint32_t before_j = ri[(static_cast<std::size_t>(pj) + ni - 1) % ni];
  const std::uint32_t after_i = rj[(static_cast<std::size_t>(pi) + 1) % nj];
  const std::uint32_t before_i = rj[(static_cast<std::size_t>(pi) + nj - 1) % nj];
  double v = 0;
  v += after_j == before_i ? 0.5 : after_j == after_i ? -0.5 : 0.0;
  v += before_j == after_i ? 0.5 : before_j == before_i ? -0.5 : 0.0;
  return v;
}

// A point's spacing: the mean length of its ring's edges. A point without a ring of its own
// (collinear neighbours, as along a contour slice) may still lie in others' rings; then its
// graph edges stand in, so that it has a scale (0 only for an isolated point). Every step reads it.
void measure_spacing(OrientState& s) {
  const auto& pos = s.pos;
  const NeighbourhoodGraph& g = s.g;
  s.spacing.assign(s.n, 0.0);
  for (std::uint32_t i = 0; i < s.n; ++i) {
    double sum = 0;
    const auto ring = s.a.rings.ring(i);
    for (const std::uint32_t j : ring) sum += (pos[j] - pos[i]).norm();
    if (!ring.empty()) {
      s.spacing[i] = sum / static_cast<double>(ring.size());
      continue;
    }
    const std::size_t edges = g.offsets[i + 1] - g.offsets[i];
    for (std::size_t e = g.offsets[i]; e < g.offsets[i + 1]; ++e) sum += (pos[g.targets[e]] - pos[i]).norm();
    s.spacing[i] = edges == 0 ? 0.0 : sum / static_cast<double>(edges);
  }
}

// The cloud's noise, in spacings: the median over the points of their ring's rms height over
// their tangent plane, over sqrt 2 (both ends of a height are noisy), divided by the ring's
// spacing, less what clean samples show (the curvature's sagitta and the slices' steps: up to
// 0.07 on the referee's clean cases, 0.14-0.43 on its noisy ones).
double cloud_noise(const OrientState& s) {
  std::vector<double> ratio;
  ratio.reserve(s.n);
  for (std::uint32_t i = 0; i < s.n; ++i) {
    const auto ring = s.a.rings.ring(i);
    if (!s.a.is_distinct(i) || ring.empty()) continue;
    double s2 = 0;
    for (const std::uint32_t j : ring) {
      const double z = (s.pos[j] - s.pos[i]).dot(s.a.normals[i]);
      s2 += z * z;
    }
    if (s.spacing[i] > 0) ratio.push_back(std::sqrt(s2 / (2.0 * static_cast<double>(ring.size()))) / s.spacing[i]);
  }
  if (ratio.empty()) return 0;
  const auto mid = ratio.begin() + static_cast<std::ptrdiff_t>(ratio.size() / 2);
  std::nth_element(ratio.begin(), mid, ratio.end());
  return std::max(0.0, *mid - s.p.convexity_clean_noise);
}

}  // namespace

void vote_on_edges(OrientState& s) {
  measure_spacing(s);
  s.noise = cloud_noise(s);
  const auto& pos = s.pos;
  const PointAnalysis& a = s.a;
  const OrientationParams& p = s.p;
  const NeighbourhoodGraph& g = s.g;
  // In the graph's CSR layout (each undirected edge stored twice, same value).
  s.vote.assign(g.targets.size(), 0.0);
  auto conf = [&](std::size_t i) { return std::max(a.confidence[i], p.confidence_floor); };
  const double length_power = p.edge_length_fade > 0
                                  ? p.edge_length_power * std::max(0.0, 1.0 - s.noise / p.edge_length_fade)
                                  : p.edge_length_power;
  for (std::size_t i = 0; i < s.n; ++i)
    for (std::size_t e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
      const std::uint32_t j = g.targets[e];
      const double dot = a.normals[i].dot(a.normals[j]);
      const double wind = g.mutual[e] ? winding_vote(a.rings, static_cast<std::uint32_t>(i), j) : 0.0;
      // Convexity: with both normals on the same side, each point lies on the same side of the
      // other's tangent plane (below both for a convex bend, above both for a concave one). At a
      // sharp edge n_i . n_j is near 0 and says little; this term is largest there.
      const Eigen::Vector3d u = pos[j] - pos[i];
      const double len2 = u.squaredNorm();
      // Under noise only the part of each offset beyond the noise counts: on a noisy plane the two
      // offsets are one height difference with opposite signs, so that every agreeing pair voted
      // "opposite" (docs/reconstruction.md, "Convexity under noise"). Clamped to [-1, 1] so that
      // the ratio of what is left never outvotes the normals.
      const double clear =
          p.convexity_noise_clearance * std::numbers::sqrt2 * s.noise * 0.5 * (s.spacing[i] + s.spacing[j]);
      auto beyond = [clear](double offset) { return std::copysign(std::max(0.0, std::abs(offset) - clear), offset); };
      const double convex =
          len2 > 0 ? std::clamp(4 * beyond(u.dot(a.normals[i])) * beyond(-u.dot(a.normals[j])) / len2, -1.0, 1.0) : 0.0;
      s.vote[e] = std::sqrt(conf(i) * conf(j)) * (dot + p.winding_weight * wind + p.convexity_weight * convex);
      // A long edge is the likelier bridge across a thin part (docs/reconstruction.md, "Long edges").
      const double h = 0.5 * (s.spacing[i] + s.spacing[j]);
      if (length_power > 0 && h * h < len2) s.vote[e] *= std::pow(h / std::sqrt(len2), length_power);
    }
}

}  // namespace onering::detail
