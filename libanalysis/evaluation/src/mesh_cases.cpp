// Benchmark point sets with ground-truth normals from a triangle mesh (paper section 7.2; the
// variants of the referee's make_cases.py, reimplemented; see the header for the table).

#include "onering/evaluation/mesh_cases.hpp"

#include "onering/core/error.hpp"

#include "onering/core/rng.hpp"

#include "contour_sampling.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <tuple>

namespace onering::evaluation {

namespace {

constexpr std::string_view kNames[] = {"vertices",   "uniform", "noise_low", "noise_med",
                                       "noise_high", "stripes", "gradient",  "contour"};

// FNV-1a: a stable 64-bit hash of a variant name, for the per-variant seeds.
constexpr std::uint64_t hash_name(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : s) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

Rng stream(std::uint64_t seed, std::string_view what, std::uint64_t salt = 0) {
  return Rng(splitmix64(splitmix64(seed ^ hash_name(what)) ^ salt));
}

// Standard normal deviates by the Box-Muller transform (both values used), so that the cases do
// not depend on the standard library's distribution implementation.
class Gaussian {
 public:
  explicit Gaussian(Rng& rng) : rng_(rng) {}
  double operator()() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - rng_.uniform();  // (0, 1]
    const double u2 = rng_.uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2 * std::numbers::pi * u2);
    has_spare_ = true;
    return r * std::cos(2 * std::numbers::pi * u2);
  }

 private:
  Rng& rng_;
  double spare_ = 0;
  bool has_spare_ = false;
};

void validate(const MeshCaseParams& p) {
  if (p.n < 1) throw ParameterError("mesh cases: n must be at least 1");
  if (!(p.stripe_periods > 0)) throw ParameterError("mesh cases: stripe_periods must be > 0");
  if (!(p.stripe_density > 0 && p.stripe_density <= 1))
    throw ParameterError("mesh cases: stripe_density must be in (0, 1]");
  if (!(p.gradient_min > 0 && p.gradient_min <= 1)) throw ParameterError("mesh cases: gradient_min must be in (0, 1]");
  if (p.density_axis < 0 || p.density_axis > 2) throw ParameterError("mesh cases: density_axis must be 0, 1 or 2");
  if (p.contour_axis < 0 || p.contour_axis > 2) throw ParameterError("mesh cases: contour_axis must be 0, 1 or 2");
  if (!(p.contour_ratio > 0)) throw ParameterError("mesh cases: contour_ratio must be > 0");
}

// Uniform-by-area sampling of faces and barycentric positions (square-root rule).
class AreaSampler {
 public:
  explicit AreaSampler(const ReferenceSurface& m) : mesh_(m), cdf_(m.face_areas.size()) {
    std::partial_sum(m.face_areas.begin(), m.face_areas.end(), cdf_.begin());
  }
  // One sample: position and its face.
  std::pair<Eigen::Vector3d, std::size_t> operator()(Rng& rng) const {
    const double r = rng.uniform() * cdf_.back();
    const auto it = std::upper_bound(cdf_.begin(), cdf_.end(), r);
    const auto f = static_cast<std::size_t>(
        std::min<std::ptrdiff_t>(it - cdf_.begin(), static_cast<std::ptrdiff_t>(cdf_.size()) - 1));
    const double s = std::sqrt(rng.uniform()), r2 = rng.uniform();
    const double u = 1.0 - s, v = s * (1.0 - r2), w = s * r2;
    const auto& t = mesh_.faces[f];
    return {u * mesh_.positions[t[0]] + v * mesh_.positions[t[1]] + w * mesh_.positions[t[2]], f};
  }

 private:
  const ReferenceSurface& mesh_;
  std::vector<double> cdf_;
};

void sample_uniform(const ReferenceSurface& m, std::size_t n, Rng rng, MeshCase& c) {
  const AreaSampler sample(m);
  c.points.positions.reserve(n);
  c.truth.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto [p, f] = sample(rng);
    c.points.positions.push_back(p);
    c.truth.push_back(m.face_normals[f]);
  }
}

// Rejection sampling: uniform candidates accepted with probability density(p) in (0, 1].
template <class Density>
void sample_density(const ReferenceSurface& m, std::size_t n, Rng rng, Density&& density, MeshCase& c) {
  const AreaSampler sample(m);
  c.points.positions.reserve(n);
  c.truth.reserve(n);
  while (c.points.positions.size() < n) {
    const auto [p, f] = sample(rng);
    if (rng.uniform() < density(p)) {
      c.points.positions.push_back(p);
      c.truth.push_back(m.face_normals[f]);
    }
  }
}

}  // namespace

std::string_view variant_name(MeshVariant v) { return kNames[static_cast<std::size_t>(v)]; }

std::optional<MeshVariant> parse_variant(std::string_view name) {
  for (const MeshVariant v : kMeshVariants)
    if (variant_name(v) == name) return v;
  return std::nullopt;
}

std::vector<MeshVariant> parse_variants(std::string_view list) {
  if (list == "all") return {std::begin(kMeshVariants), std::end(kMeshVariants)};
  std::vector<MeshVariant> out;
  std::size_t pos = 0;
  while (pos <= list.size()) {
    const std::size_t comma = std::min(list.find(',', pos), list.size());
    const std::string_view item = list.substr(pos, comma - pos);
    if (!item.empty()) {
      const auto v = parse_variant(item);
      if (!v) {
        std::string known;
        for (const std::string_view k : kNames) known += (known.empty() ? "" : ", ") + std::string(k);
        throw ParameterError("unknown variant '" + std::string(item) + "' (known: all, " + known + ")");
      }
      if (std::find(out.begin(), out.end(), *v) == out.end()) out.push_back(*v);
    }
    pos = comma + 1;
  }
  if (out.empty()) throw ParameterError("no variant given");
  return out;
}

double variant_noise_sigma(MeshVariant v) {
  switch (v) {
    case MeshVariant::NoiseLow:
      return 0.00125;
    case MeshVariant::NoiseMed:
      return 0.006;
    case MeshVariant::NoiseHigh:
      return 0.012;
    default:
      return 0;
  }
}

ReferenceSurface normalised_mesh(const ReferenceSurface& mesh) {
  ONERING_ASSERT(!mesh.positions.empty());
  Eigen::Vector3d lo = mesh.positions.front(), hi = lo;
  for (const Eigen::Vector3d& p : mesh.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double diag = (hi - lo).norm();
  ONERING_ASSERT(diag > 0);
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  ReferenceSurface m = mesh;
  for (Eigen::Vector3d& p : m.positions) p = (p - centre) / diag;
  for (double& a : m.face_areas) a /= diag * diag;
  return m;
}

std::vector<std::uint32_t> seeded_subset(std::size_t n, std::size_t m, std::uint64_t seed) {
  std::vector<std::uint32_t> idx(n);
  std::iota(idx.begin(), idx.end(), 0u);
  if (m == 0 || m >= n) return idx;
  Rng rng(splitmix64(seed));
  for (std::size_t i = 0; i < m; ++i) {  // partial Fisher-Yates
    const std::size_t j = i + static_cast<std::size_t>(rng.uniform() * static_cast<double>(n - i));
    std::swap(idx[i], idx[std::min(j, n - 1)]);
  }
  idx.resize(m);
  std::sort(idx.begin(), idx.end());
  return idx;
}

std::vector<Eigen::Vector3d> gaussian_vectors(std::size_t n, std::uint64_t seed) {
  Rng rng = stream(seed, "gaussian_vectors");
  Gaussian gauss(rng);
  std::vector<Eigen::Vector3d> out(n);
  for (Eigen::Vector3d& g : out)
    for (int d = 0; d < 3; ++d) g[d] = gauss();
  return out;
}

MeshCase make_mesh_case(const ReferenceSurface& input, MeshVariant variant, const MeshCaseParams& p) {
  validate(p);
  ONERING_ASSERT(!input.faces.empty());
  const ReferenceSurface m = normalised_mesh(input);
  const std::string_view name = variant_name(variant);
  MeshCase c;
  c.variant = variant;
  Eigen::Vector3d lo = m.positions.front(), hi = lo;
  for (const Eigen::Vector3d& q : m.positions) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const int ax = p.density_axis;
  auto axis_coord = [&](const Eigen::Vector3d& q) {
    return hi[ax] > lo[ax] ? (q[ax] - lo[ax]) / (hi[ax] - lo[ax]) : 0.0;
  };
  switch (variant) {
    case MeshVariant::Vertices:
      for (std::size_t v = 0; v < m.positions.size(); ++v)
        if (m.has_vertex_normal(v)) {
          c.points.positions.push_back(m.positions[v]);
          c.truth.push_back(m.vertex_normals[v]);
        }
      break;
    case MeshVariant::Uniform:
      sample_uniform(m, p.n, stream(p.seed, "uniform"), c);
      break;
    case MeshVariant::NoiseLow:
    case MeshVariant::NoiseMed:
    case MeshVariant::NoiseHigh: {
      sample_uniform(m, p.n, stream(p.seed, "uniform"), c);  // the very same clean points as `uniform`
      c.noise_sigma = variant_noise_sigma(variant);
      Rng rng = stream(p.seed, name);
      Gaussian gauss(rng);
      for (Eigen::Vector3d& q : c.points.positions)
        for (int d = 0; d < 3; ++d) q[d] += c.noise_sigma * gauss();
      break;
    }
    case MeshVariant::Stripes:
      sample_density(
          m, p.n, stream(p.seed, name),
          [&](const Eigen::Vector3d& q) {
            const double phase = axis_coord(q) * p.stripe_periods;
            return phase - std::floor(phase) < 0.5 ? p.stripe_density : 1.0;
          },
          c);
      break;
    case MeshVariant::Gradient:
      sample_density(
          m, p.n, stream(p.seed, name),
          [&](const Eigen::Vector3d& q) { return 1.0 - (1.0 - p.gradient_min) * std::clamp(axis_coord(q), 0.0, 1.0); },
          c);
      break;
    case MeshVariant::Contour:
      detail::sample_contours(m, p, stream(p.seed, name), c);
      break;
  }
  c.eval_indices = seeded_subset(c.points.size(), p.eval_n, splitmix64(p.seed ^ hash_name(name)) ^ 77);
  return c;
}

}  // namespace onering::evaluation
