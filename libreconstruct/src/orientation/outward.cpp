// Step 4 of the orientation: each component outward, by the signed volume of its oriented fan
// soup; components inside other components (cavities) by the parity of their nesting, tested
// with the generalised winding number. A component whose volume does not decide may be two closed
// parts joined across a gap, one turned inward: the soup's winding off each point tells them apart.

#include "state.hpp"

#include "min_cut.hpp"

#include "onering/core/error.hpp"
#include "onering/core/parallel_for.hpp"
#include "onering/core/winding_number.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace onering::detail {

void OrientState::build_fan_soup(std::size_t c) {
  std::vector<Triangle>& out = soups[c];
  std::vector<std::uint32_t>& groups = fans[c];
  out.clear();
  groups.clear();
  for (const std::uint32_t i : members[c]) {
    groups.push_back(static_cast<std::uint32_t>(out.size()));
    const auto ring = a.rings.ring(i);
    if (ring.size() < 3) continue;
    for (std::size_t k = 0; k < ring.size(); ++k) {
      std::uint32_t b = ring[k], d = ring[(k + 1) % ring.size()];
      if (sign[i] < 0) std::swap(b, d);  // the ring winds counter-clockwise about the analysis normal
      const Eigen::Vector3d f = (pos[b] - pos[i]).cross(pos[d] - pos[i]);
      if (f.dot(normal(i)) > 0) out.push_back({i, b, d});
    }
  }
  groups.push_back(static_cast<std::uint32_t>(out.size()));
}

double OrientState::volume_ratio(std::size_t c) {
  build_fan_soup(c);
  Eigen::Vector3d o = Eigen::Vector3d::Zero();
  for (const std::uint32_t i : members[c]) o += pos[i];
  o /= static_cast<double>(members[c].size());
  double volume = 0, magnitude = 0;
  for (const Triangle& t : soups[c]) {
    const double v = (pos[t[0]] - o).dot((pos[t[1]] - o).cross(pos[t[2]] - o));
    volume += v;
    magnitude += std::abs(v);
  }
  return magnitude > 0 ? volume / magnitude : 0.0;
}

double OrientState::winding_reading(const WindingTree& tree, std::uint32_t i, double ahead_cap,
                                    double behind_cap) const {
  if (!(spacing[i] > 0)) return 0.0;
  const double off = p.winding_offset * spacing[i];
  const double w_in = tree.at(pos[i] - std::min(off, behind_cap) * normal(i));
  const double w_out = tree.at(pos[i] + std::min(off, ahead_cap) * normal(i));
  const double jump = w_in - w_out;
  // One layer of fans winds 1 more on its inner side than on its outer; much less than that,
  // and the two offsets do not have the soup between them.
  if (jump < 0.5) return 0.0;
  const double d = (w_in + w_out) / jump;
  return std::abs(d) >= p.winding_min_reading ? std::clamp(d, -1.0, 1.0) : 0.0;
}

std::vector<std::optional<WindingTree>> OrientState::winding_trees_for(std::span<const std::uint32_t> points,
                                                                       bool rebuild_soups) {
  std::vector<std::optional<WindingTree>> trees(comp.count);
  for (const std::uint32_t i : points) {
    const std::size_t c = comp.label[i];
    if (trees[c]) continue;
    if (rebuild_soups) build_fan_soup(c);
    trees[c].emplace(winding_tree(c));
  }
  return trees;
}

void OrientState::add_agreement(MinCut& cut, std::uint32_t i) const {
  for (std::size_t e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
    const std::uint32_t j = g.targets[e];
    if (j > i) cut.add_edge(i, j, std::max(0.0, vote[e] * sign[i] * sign[j]));
  }
}

namespace {

// About `count` members of m, evenly spread.
std::vector<std::uint32_t> sample(const std::vector<std::uint32_t>& m, std::size_t count) {
  std::vector<std::uint32_t> s;
  const std::size_t step = std::max<std::size_t>(1, m.size() / std::max<std::size_t>(count, 1));
  for (std::size_t k = step / 2; k < m.size() && s.size() < count; k += step) s.push_back(m[k]);
  return s;
}

// Winding number of a soup at q (exact: a few points per component).
double winding_at(const std::vector<Eigen::Vector3d>& pos, const std::vector<Triangle>& soup,
                  const Eigen::Vector3d& q) {
  double w = 0;
  for (const Triangle& t : soup) w += triangle_winding(q, pos[t[0]], pos[t[1]], pos[t[2]]);
  return w;
}

// Turns over the points of component c that lie on closed parts facing inward, by the winding
// number of its soup at winding_offset spacings on either side of each point. A part
// oriented outward winds m (the fans' overlap) on its inner side and 0 on its outer side; one
// turned inward winds 0 and -m. So (w_in + w_out) / (w_in - w_out) reads +1 on the first and
// -1 on the second, whatever the overlap, and about 0 on an open sheet or across a thin part.
// The readings and the edges' agreement go into a minimum cut, as in the visibility step, so
// that the parts part where the votes are weakest (the edges across the gap). Returns the
// number of points turned; undo marks them.
std::size_t turn_inward_parts(OrientState& s, std::size_t c, std::vector<std::uint8_t>& undo) {
  const std::vector<std::uint32_t>& m = s.members[c];
  const WindingTree tree = s.winding_tree(c);
  std::vector<double> reading(m.size(), 0.0);
  parallel_for(m.size(), part_of(s.control, 0.5, 0.8),
               [&](std::size_t k, int) { reading[k] = s.winding_reading(tree, m[k]); });
  if (std::none_of(reading.begin(), reading.end(), [](double d) { return d < 0; })) return 0;
  MinCut cut(s.n);
  for (std::size_t k = 0; k < m.size(); ++k) {
    const std::uint32_t i = m[k];
    s.add_agreement(cut, i);
    if (reading[k] > 0) cut.add_source(i, s.p.inward_part_weight * reading[k]);
    if (reading[k] < 0) cut.add_sink(i, -s.p.inward_part_weight * reading[k]);
  }
  cut.solve();
  std::size_t turned = 0;
  for (const std::uint32_t i : m) {
    undo[i] = cut.sink_side(i);
    if (undo[i]) {
      s.sign[i] = static_cast<std::int8_t>(-s.sign[i]);
      ++turned;
    }
  }
  return turned;
}

}  // namespace

void orient_outward(OrientState& s) {
  const OrientationParams& p = s.p;
  s.comp = connected_components(s.g, s.a);
  const std::size_t count = s.comp.count;
  s.members.assign(count, {});
  for (const std::uint32_t v : s.seeds) s.members[s.comp.label[v]].push_back(v);
  for (auto& m : s.members) std::sort(m.begin(), m.end());
  s.soups.assign(count, {});
  s.fans.assign(count, {});
  s.flip.assign(count, 0);
  s.ambiguous.assign(count, 0);
  s.large.assign(count, 0);
  std::vector<std::uint8_t> undo(s.n, 0);
  for (std::size_t c = 0; c < count; ++c) {
    s.large[c] = s.members[c].size() >= p.min_component;
    if (!s.large[c]) continue;
    double ratio = s.volume_ratio(c);
    // Two closed parts that a few noisy rings join across a gap are one component, and when the
    // facing walls' normals agreed one part turned inward: its volume cancels the other's. The
    // winding of the soup just off each point tells the parts apart (turn_inward_parts).
    if (std::abs(ratio) < p.min_volume_ratio && p.inward_part_weight > 0) {
      const std::size_t turned = turn_inward_parts(s, c, undo);
      if (turned > 0) {
        const double again = s.volume_ratio(c);
        if (std::abs(again) >= p.min_volume_ratio) {
          ratio = again;
          s.r.inward_parts_turned += turned;
        } else {
          for (const std::uint32_t i : s.members[c])
            if (undo[i]) s.sign[i] = static_cast<std::int8_t>(-s.sign[i]);
          ratio = s.volume_ratio(c);
        }
      }
    }
    s.ambiguous[c] = std::abs(ratio) < p.min_volume_ratio;
    s.flip[c] = ratio < 0;
  }
  if (s.control.progress && !s.control.progress(0.8)) throw Cancelled();
  // Cavities: a component inside an odd number of the others (the largest few) is a boundary of
  // the solid seen from inside: its outward side faces its enclosing component's inside.
  std::vector<std::size_t> order;
  for (std::size_t c = 0; c < count; ++c)
    if (s.large[c] && !s.ambiguous[c]) order.push_back(c);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t x, std::size_t y) { return s.members[x].size() > s.members[y].size(); });
  if (order.size() > 16) order.resize(16);
  std::vector<double> multiplicity(count, 1.0);
  if (order.size() > 1)
    for (const std::size_t d : order) {
      // How many fans overlap: the winding just inside a few points of the component itself.
      const std::vector<std::uint32_t> q = sample(s.members[d], 2);
      double m = 0;
      for (const std::uint32_t i : q) {
        const Eigen::Vector3d inward = (s.flip[d] ? 1.0 : -1.0) * s.normal(i);
        m += std::abs(winding_at(s.pos, s.soups[d], s.pos[i] + 0.5 * s.spacing[i] * inward));
      }
      multiplicity[d] = std::max(m / static_cast<double>(std::max<std::size_t>(q.size(), 1)), 1e-9);
    }
  for (const std::size_t c : order) {
    if (order.size() < 2) break;
    int depth = 0;
    const std::vector<std::uint32_t> q = sample(s.members[c], 8);
    for (const std::size_t d : order) {
      if (d == c) continue;
      double w = 0;
      for (const std::uint32_t i : q) w += winding_at(s.pos, s.soups[d], s.pos[i]);
      w /= multiplicity[d] * static_cast<double>(q.size());
      if (s.flip[d]) w = -w;
      if (w > 0.5) ++depth;
    }
    if (depth % 2 == 1) s.flip[c] = !s.flip[c];
  }
  for (std::size_t c = 0; c < count; ++c) {
    s.r.flipped_components += s.flip[c] && s.large[c];
    (s.large[c] ? s.r.components : s.r.small_components) += 1;
  }
  for (std::size_t c = 0; c < count; ++c) s.r.ambiguous_components += s.ambiguous[c];
}

}  // namespace onering::detail
