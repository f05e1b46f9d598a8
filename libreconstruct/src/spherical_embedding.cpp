// The reconstruction of section 8.1 as a sequence of its steps, timed, with the report
// (spherical_embedding.hpp).

#include "onering/reconstruct/spherical_embedding.hpp"

#include "mesh_assembly.hpp"

#include "onering/core/error.hpp"
#include "onering/reconstruct/convex_hull.hpp"
#include "onering/reconstruct/disk_growing.hpp"
#include "onering/reconstruct/neighbourhood_graph.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace onering {

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

class StepClock {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

using detail::point;

// Vertex normals: the analysis normal of each point, except where it points against the mesh's
// own area-weighted vertex normal (a point whose analysis normal is wrong): there the mesh's.
void set_vertex_normals(Mesh& m, std::span<const std::uint32_t> point_of, std::span<const Eigen::Vector3d> normals) {
  m.update_face_normals();
  for (const auto v : m.vertices()) {
    Eigen::Vector3d area = Eigen::Vector3d::Zero();
    for (const auto f : m.vf_range(v)) {
      auto it = m.cfv_begin(f);
      const Eigen::Vector3d a = point(m, *it), b = point(m, *++it), c = point(m, *++it);
      area += (b - a).cross(c - a);
    }
    Eigen::Vector3d nv = normals[point_of[static_cast<std::size_t>(v.idx())]];
    if (nv.dot(area) < 0 && area.norm() > 0) nv = area.normalized();
    m.set_normal(v, Mesh::Normal(nv.x(), nv.y(), nv.z()));
  }
}

void describe_mesh(const Mesh& m, std::span<const std::uint32_t> point_of, const NeighbourhoodGraph& g,
                   std::span<const Eigen::Vector3d> pos, std::span<const Eigen::Vector3d> normals,
                   const SphericalEmbeddingParams& p, EmbeddingReport& r) {
  r.vertices = m.n_vertices();
  r.faces = m.n_faces();
  r.edges = m.n_edges();
  r.euler = static_cast<long>(r.vertices) - static_cast<long>(r.edges) + static_cast<long>(r.faces);
  const SoupTopology t = soup_topology(soup_from_mesh(m));
  r.boundary_edges = t.boundary_edges;
  r.non_manifold_edges = t.non_manifold_edges + t.inconsistent_edges;
  r.non_manifold_vertices = t.non_manifold_vertices;
  r.unreferenced_vertices = t.unreferenced_vertices;
  r.faces_against_normals = count_faces_against(m, point_of, normals);
  // Local spacing: the mean length of a point's graph edges (the global mean for stray points).
  double total = 0;
  std::size_t count = 0;
  std::vector<double> spacing(pos.size(), 0.0);
  for (std::size_t i = 0; i < pos.size(); ++i) {
    for (const std::uint32_t j : g.neighbours(i)) spacing[i] += (pos[i] - pos[j]).norm();
    total += spacing[i];
    count += g.degree(i);
    if (g.degree(i) > 0) spacing[i] /= static_cast<double>(g.degree(i));
  }
  const double global = count ? total / static_cast<double>(count) : 1.0;
  double sum = 0;
  for (const auto e : m.edges()) {
    const std::uint32_t i = point_of[static_cast<std::size_t>(e.v0().idx())], j = point_of[static_cast<std::size_t>(e.v1().idx())];
    const double si = spacing[i] > 0 ? spacing[i] : global, sj = spacing[j] > 0 ? spacing[j] : global;
    const double ratio = (pos[i] - pos[j]).norm() / (0.5 * (si + sj));
    sum += ratio;
    r.max_edge_ratio = std::max(r.max_edge_ratio, ratio);
    r.long_edges += ratio > p.long_edge_ratio;
    r.edges_not_in_graph += !has_graph_edge(g, i, j);
  }
  r.mean_edge_ratio = r.edges ? sum / static_cast<double>(r.edges) : 0.0;
  r.long_edge_ratio = p.long_edge_ratio;
}

// Every refusal reads the same whichever step finds the problem; the step says what it found.
std::string refusal(const std::string& reason) { return "cannot reconstruct: " + reason; }

}  // namespace

std::string refusal_message(const EmbeddingInput& check) { return refusal(check.reason); }

SphericalEmbedding spherical_embedding(const PointSet& points, const PointAnalysis& a,
                                       const SphericalEmbeddingParams& p, const RunControl& control) {
  const std::size_t n = points.size();
  ONERING_ASSERT(a.size() == n);
  const std::span<const Eigen::Vector3d> pos = points.positions;
  auto progress = [&](double f) {
    if (control.progress && !control.progress(f)) throw Cancelled();
  };
  SphericalEmbedding out;
  EmbeddingReport& r = out.report;
  StepClock clock;
  r.points = n;

  // 0. Graph and input check.
  const NeighbourhoodGraph g = neighbourhood_graph(a);
  r.seconds.graph = clock.lap();
  r.input = check_embedding_input(g, pos, a, p.input);
  r.seconds.check = clock.lap();
  if (r.input.problem != InputProblem::None) throw InputError(refusal_message(r.input));
  r.stray_points = r.input.stray_points;
  progress(0.1);

  // 1-2. Disks and equator.
  const Hemispheres disks = grow_disks(g, pos, r.input.start);
  r.north = disks.north;
  r.south = disks.south;
  r.band = disks.band_size;
  r.diameter = disks.diameter;
  r.seconds.disks = clock.lap();
  if (disks.band_size < 3)
    throw InputError(refusal("the two disks meet in fewer than 3 points (too few points to embed)"));
  Equator eq;
  try {
    eq = isomap_equator(g, pos, disks.band, p.isomap);
  } catch (const InputError& e) {
    throw InputError(refusal(e.what()));
  }
  r.equator_eigen_ratio = eq.lambda1 > 0 ? eq.lambda2 / eq.lambda1 : 0.0;
  r.equator_largest_gap = eq.largest_gap;
  r.landmarks = eq.landmarks;
  r.seconds.isomap = clock.lap();
  progress(0.2);

  // 3. The sphere.
  r.sphere_stats = place_on_sphere(g, pos, a, disks, eq, p.placement, RunControl{control.threads, {}});
  out.sphere = std::move(r.sphere_stats.sphere);
  r.sphere_stats.sphere.clear();
  r.seconds.placement = clock.lap();
  progress(0.5);

  // 4. Hull over the embedded points; mesh over all distinct points (vertex v = v-th distinct).
  std::vector<std::uint32_t> vertex_of(n, kNone), point_of, embedded_points;
  std::vector<Eigen::Vector3d> vertex_pos, sphere_pts;
  for (std::size_t i = 0; i < n; ++i) {
    if (!a.is_distinct(i)) continue;
    vertex_of[i] = static_cast<std::uint32_t>(point_of.size());
    point_of.push_back(static_cast<std::uint32_t>(i));
    vertex_pos.push_back(pos[i]);
    if (r.input.embedded[i]) {
      embedded_points.push_back(static_cast<std::uint32_t>(i));
      sphere_pts.push_back(out.sphere[i]);
    }
  }
  r.distinct = point_of.size();
  const SphereHull hull = sphere_hull(sphere_pts);
  r.hull_faces = hull.faces.size();
  r.hull_missing = hull.missing.size();
  r.hull_joggled = hull.joggled;
  std::vector<std::array<std::uint32_t, 3>> faces;
  faces.reserve(hull.faces.size());
  for (const auto& f : hull.faces)
    faces.push_back({vertex_of[embedded_points[f[0]]], vertex_of[embedded_points[f[1]]], vertex_of[embedded_points[f[2]]]});
  out.mesh = detail::mesh_from_closed_faces(vertex_pos, faces);
  r.seconds.hull = clock.lap();
  progress(0.6);

  // Points the hull left out, and stray points, into the nearest face; on the sphere each goes
  // to the centre of the face it split.
  std::vector<std::uint32_t> insert;
  for (const std::uint32_t k : hull.missing) insert.push_back(vertex_of[embedded_points[k]]);
  for (std::size_t v = 0; v < point_of.size(); ++v)
    if (!r.input.embedded[point_of[v]]) insert.push_back(static_cast<std::uint32_t>(v));
  std::sort(insert.begin(), insert.end());
  const auto split = detail::insert_vertices(out.mesh, insert, p.insertion_candidates);
  for (std::size_t k = 0; k < insert.size(); ++k) {
    const std::uint32_t i = point_of[insert[k]];
    if (r.input.embedded[i]) continue;  // keeps its own sphere position
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const std::uint32_t v : split[k]) c += out.sphere[point_of[v]];
    out.sphere[i] = c.norm() > 0 ? Eigen::Vector3d(c.normalized()) : Eigen::Vector3d(0, 0, 1);
  }
  r.seconds.insertion = clock.lap();
  progress(0.7);

  // The hull's winding is outward when the sphere placement kept the rings counter-clockwise;
  // should most faces still point against their corners' normals, turn them over before the
  // swaps, which judge faces by those normals.
  const std::size_t against = count_faces_against(out.mesh, point_of, a.normals);
  if (2 * against > out.mesh.n_faces()) {
    out.mesh = detail::reversed(out.mesh);
    r.reversed = true;
  }

  // 5. Edge swaps in 3-D.
  r.swaps = swap_edges(out.mesh, point_of, g, a.normals, p.swaps);
  // Folded patches (thin parts embedded mirrored) are beyond swaps: their vertices are moved
  // into sound faces, and the swaps run again over the faces the moves made; the moves see the
  // swapped faces in turn, up to fold_cycles times.
  r.folds.against_before = count_faces_against(out.mesh, point_of, a.normals);
  r.folds.against_after = r.folds.against_before;
  for (int cycle = 0; cycle < p.fold_cycles; ++cycle) {
    const FoldRepairReport folds = repair_folds(out.mesh, point_of, a.normals, p.folds);
    r.folds.moved += folds.moved;
    r.folds.rounds += folds.rounds;
    if (folds.moved == 0) break;
    r.swaps += swap_edges(out.mesh, point_of, g, a.normals, p.swaps);
    r.folds.against_after = count_faces_against(out.mesh, point_of, a.normals);
  }
  r.seconds.swaps = clock.lap();
  progress(0.9);

  // 6. Outward, normals, the report; copies of a point share its sphere position.
  r.volume = detail::signed_volume(out.mesh);
  if (r.volume < 0) {
    out.mesh = detail::reversed(out.mesh);
    r.volume = -r.volume;
    r.reversed = !r.reversed;
  }
  set_vertex_normals(out.mesh, point_of, a.normals);
  for (std::size_t i = 0; i < n; ++i)
    if (!a.is_distinct(i)) out.sphere[i] = out.sphere[a.first_of[i]];
  describe_mesh(out.mesh, point_of, g, pos, a.normals, p, r);
  r.seconds.finish = clock.lap();
  progress(1.0);
  return out;
}

}  // namespace onering
