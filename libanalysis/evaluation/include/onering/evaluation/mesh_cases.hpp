#pragma once
/// \file evaluation/mesh_cases.hpp
/// Point sets with ground-truth normals made from a triangle mesh, for the real-data comparison
/// of paper section 7.2 (table 1, figure 8). The variants follow the referee's case generator
/// (../shared/peers/make_cases.py) in meaning, not bit for bit (different random generator):
///
/// | variant      | points                                                     | truth                      |
/// |--------------|------------------------------------------------------------|----------------------------|
/// | `vertices`   | the mesh's vertices that have an area-weighted normal      | area-weighted vertex normal |
/// | `uniform`    | N points uniform by area                                   | the sampled face's normal  |
/// | `noise_low`, `noise_med`, `noise_high` | the `uniform` points + Gaussian noise, sigma = 0.125 %, 0.6 %, 1.2 % of
/// the bounding-box diagonal per coordinate (PCPNet) | the clean point's normal | | `stripes`    | N points; density x
/// 0.05 in half of each of 10 periods along x | face normal            | | `gradient`   | N points; density falling
/// linearly along x from 1 to 0.05  | face normal                | | `contour`    | planar sections z = const (CT /
/// range slices), chained into polylines and sampled at arclength spacing s, planes 8 s apart, s chosen for about N
/// points | the crossed triangle's normal |
///
/// Every case is in the mesh's normalised frame: centred on its bounding-box centre and scaled so
/// that the bounding-box diagonal is 1 (as the referee does). Deterministic: the same mesh, variant
/// and params give bit-identical cases (one SplitMix64 stream per variant, seeded from
/// MeshCaseParams::seed and the variant's name).

#include "onering/core/point_set.hpp"
#include "onering/evaluation/reference_surface.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace onering::evaluation {

enum class MeshVariant : std::uint8_t { Vertices, Uniform, NoiseLow, NoiseMed, NoiseHigh, Stripes, Gradient, Contour };

/// Every variant, in the order of the table above.
inline constexpr MeshVariant kMeshVariants[] = {MeshVariant::Vertices, MeshVariant::Uniform,   MeshVariant::NoiseLow,
                                                MeshVariant::NoiseMed, MeshVariant::NoiseHigh, MeshVariant::Stripes,
                                                MeshVariant::Gradient, MeshVariant::Contour};

/// "vertices", "uniform", "noise_low", "noise_med", "noise_high", "stripes", "gradient", "contour".
std::string_view variant_name(MeshVariant v);
/// Inverse of variant_name; std::nullopt for anything else.
std::optional<MeshVariant> parse_variant(std::string_view name);
/// "all" or a comma list of variant names. \throws ParameterError naming an unknown variant.
std::vector<MeshVariant> parse_variants(std::string_view list);

/// The noise sigma of a noise variant as a fraction of the bounding-box diagonal (0 for the others).
double variant_noise_sigma(MeshVariant v);

struct MeshCaseParams {
  std::size_t n = 100000;        ///< points of the sampled variants (`contour`: about this many). >= 1.
  std::uint64_t seed = 0;        ///< every variant's stream derives from it
  std::size_t eval_n = 5000;     ///< size of the scored subset (PCPNet and the referee: 5 000); 0 = all points
  double stripe_periods = 10;    ///< `stripes`: periods along the density axis
  double stripe_density = 0.05;  ///< `stripes`: relative density inside the sparse half of each period
  double gradient_min = 0.05;    ///< `gradient`: relative density at the far end of the density axis
  int density_axis = 0;          ///< `stripes`, `gradient`: 0 = x, 1 = y, 2 = z
  int contour_axis = 2;          ///< `contour`: the planes are axis = const
  double contour_ratio = 8;      ///< `contour`: plane spacing / spacing along a contour
};

/// One case: points with their true unit normals and the scored subset.
struct MeshCase {
  MeshVariant variant = MeshVariant::Uniform;
  PointSet points;                          ///< N positions (normalised frame); no normals
  std::vector<Eigen::Vector3d> truth;       ///< N unit normals (unoriented for scoring)
  std::vector<std::uint32_t> eval_indices;  ///< min(eval_n, N) sorted, distinct indices of scored points
  double noise_sigma = 0;                   ///< noise variants: sigma per coordinate (diagonal = 1)
  // contour variant only
  double plane_spacing = 0;    ///< distance between consecutive planes
  double along_spacing = 0;    ///< arclength spacing s along each contour
  std::size_t contours = 0;    ///< polylines the sections were chained into
  std::size_t planes_hit = 0;  ///< planes that cross the mesh
};

/// The mesh centred on its bounding-box centre and scaled to bounding-box diagonal 1.
ReferenceSurface normalised_mesh(const ReferenceSurface& mesh);

/// Builds one variant from `mesh` (normalised first, see normalised_mesh).
/// \pre mesh has at least one face. \throws ParameterError for params out of range.
MeshCase make_mesh_case(const ReferenceSurface& mesh, MeshVariant variant, const MeshCaseParams& params = {});

/// min(m, n) sorted distinct indices of [0, n), uniformly chosen with `seed` (m = 0: all n).
std::vector<std::uint32_t> seeded_subset(std::size_t n, std::size_t m, std::uint64_t seed);

/// n vectors of three independent standard-normal deviates (Box-Muller on SplitMix64), seeded:
/// the same n and seed give the same vectors, and the first m of n are those of m.
std::vector<Eigen::Vector3d> gaussian_vectors(std::size_t n, std::uint64_t seed);

}  // namespace onering::evaluation
