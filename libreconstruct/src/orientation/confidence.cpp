// Step 7 of the orientation: the result. Every large component's points take their signs and
// the component's flip; small components (and isolated points) follow the nearest large ones as
// one block; points whose oriented neighbours vote against them are flagged, and strays chained
// to a confidently oriented one are not.

#include "state.hpp"

#include "onering/core/knn_index.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

namespace onering::detail {

namespace {

// Chains of strays, as along a straight stretch of a contour slice where no point has a ring: a
// stray whose nearest large-component point agrees with it but lies beyond its reach is
// confident when a confidently oriented stray lies within the reach, their normals agreeing as
// closely. After the conflict test, so that a flagged stray neither joins a chain nor starts one.
// A worklist from the confident strays: each stray is reached once per link, in any order.
void chain_strays(OrientState& s, const std::vector<std::uint32_t>& strays, const std::vector<double>& reach_of,
                  const std::vector<std::uint8_t>& conflict) {
  OrientationResult& r = s.r;
  std::vector<Eigen::Vector3d> stray_pos;
  stray_pos.reserve(strays.size());
  for (const std::uint32_t v : strays) stray_pos.push_back(s.pos[v]);
  const KnnIndex near(stray_pos);
  const std::size_t m = std::min<std::size_t>(s.p.stray_chain_neighbours, strays.size() - 1);
  // Reverse links (u's slot, follower's slot): the strays that have u among their nearest
  // within their reach, grouped by u once sorted.
  std::vector<std::uint32_t> idx(m);
  std::vector<double> d2(m);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> link;
  for (std::size_t k = 0; k < strays.size() && m > 0; ++k) {
    if (r.confident[strays[k]] || conflict[strays[k]]) continue;
    const std::size_t found = near.neighbours_of(static_cast<std::uint32_t>(k), m, idx.data(), d2.data());
    for (std::size_t q = 0; q < found && d2[q] <= reach_of[k] * reach_of[k]; ++q)
      link.emplace_back(idx[q], static_cast<std::uint32_t>(k));
  }
  std::sort(link.begin(), link.end());
  std::vector<std::uint32_t> work;
  for (std::size_t k = 0; k < strays.size(); ++k)
    if (r.confident[strays[k]]) work.push_back(static_cast<std::uint32_t>(k));
  while (!work.empty()) {
    const std::uint32_t u = work.back();
    work.pop_back();
    for (auto it = std::lower_bound(link.begin(), link.end(), std::pair<std::uint32_t, std::uint32_t>{u, 0});
         it != link.end() && it->first == u; ++it) {
      const std::uint32_t f = it->second;
      const std::uint32_t v = strays[f];
      if (r.confident[v] || r.normals[v].dot(r.normals[strays[u]]) < s.p.stray_agreement) continue;
      r.confident[v] = 1;
      work.push_back(f);
    }
  }
}

}  // namespace

void finish_orientation(OrientState& s) {
  const PointAnalysis& a = s.a;
  const OrientationParams& p = s.p;
  const NeighbourhoodGraph& g = s.g;
  const Components& comp = s.comp;
  OrientationResult& r = s.r;
  const std::size_t n = s.n;
  r.normals.resize(n);
  r.confident.assign(n, 1);
  for (const std::uint32_t v : s.seeds) {
    const std::size_t c = comp.label[v];
    r.normals[v] = (s.flip[c] ? -1.0 : 1.0) * s.normal(v);
    if (s.ambiguous[c]) r.confident[v] = 0;
  }
  // Small components (and isolated points): as one block, by the nearest points of large
  // components. A point counts as oriented with confidence when its nearest such point is within
  // a few of its ring spacings and their normals agree closely; the others are flagged.
  std::vector<std::uint32_t> anchors;
  for (const std::uint32_t v : s.seeds)
    if (s.large[comp.label[v]]) anchors.push_back(v);
  std::vector<Eigen::Vector3d> anchor_pos;
  anchor_pos.reserve(anchors.size());
  for (const std::uint32_t v : anchors) anchor_pos.push_back(s.pos[v]);
  std::optional<KnnIndex> index;
  if (!anchors.empty()) index.emplace(anchor_pos);
  std::vector<std::uint32_t> nearest;
  std::vector<std::uint32_t> strays;   // distinct points of small components that agree with their nearest anchor
  std::vector<double> stray_reach_of;  // each one's reach, by its own and that anchor's scale
  for (std::size_t c = 0; c < comp.count; ++c) {
    if (s.large[c]) continue;
    const std::vector<std::uint32_t>& m = s.members[c];
    double agree = 0;
    nearest.assign(m.size(), 0);
    for (std::size_t k = 0; k < m.size() && index; ++k) {
      double d2 = 0;
      index->nearest(s.pos[m[k]], 1, &nearest[k], &d2);
      agree += r.normals[m[k]].dot(r.normals[anchors[nearest[k]]]);
    }
    for (std::size_t k = 0; k < m.size(); ++k) {
      const std::uint32_t v = m[k];
      if (agree < 0) r.normals[v] = -r.normals[v];
      r.confident[v] = 0;
      if (!index) continue;
      const std::uint32_t w = anchors[nearest[k]];
      const double reach = p.stray_reach * std::max(s.spacing[v], s.spacing[w]);
      const bool agrees = r.normals[v].dot(r.normals[w]) >= p.stray_agreement;
      if (agrees && (s.pos[v] - s.pos[w]).norm() <= reach) r.confident[v] = 1;
      if (agrees) {
        strays.push_back(v);
        stray_reach_of.push_back(reach);
      }
    }
  }
  // A point whose oriented neighbours vote against it is a local conflict: flagged.
  std::vector<std::uint8_t> conflict(n, 0);
  for (const std::uint32_t v : s.seeds) {
    double sum = 0, total = 0;
    for (std::size_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e) {
      const std::uint32_t w = g.targets[e];
      const double same = r.normals[v].dot(a.normals[v]) * r.normals[w].dot(a.normals[w]) > 0 ? 1.0 : -1.0;
      sum += s.vote[e] * same;
      total += std::abs(s.vote[e]);
    }
    // The visibility reading took part in the cut, so it takes part here.
    if (s.outward[v] != 0) {
      sum += p.visibility_weight * s.outward[v] * (r.normals[v].dot(a.normals[v]) > 0 ? 1.0 : -1.0);
      total += p.visibility_weight;
    }
    // Where the winding around a point decided its sign, its neighbours' votes were wrong.
    if (total > 0 && sum < p.min_agreement * total && !s.wound[v]) {
      r.confident[v] = 0;
      conflict[v] = 1;
    }
  }
  if (!strays.empty()) chain_strays(s, strays, stray_reach_of, conflict);
  for (std::size_t i = 0; i < n; ++i)
    if (!a.is_distinct(i)) {
      r.normals[i] = r.normals[a.first_of[i]];
      r.confident[i] = r.confident[a.first_of[i]];
    }
  r.unoriented = static_cast<std::size_t>(std::count(r.confident.begin(), r.confident.end(), 0));
}

}  // namespace onering::detail
