#pragma once
/// \file synthetic.hpp
/// The synthetic test suite of paper section 7.1: six shapes (flat, cylinder, sphere, saddle,
/// edge, corner) cross five sampling patterns (grid, hexagonal grid, contours, random but evenly
/// distributed, random), with adjustable curvature, tangential ("sample") and normal ("function")
/// noise, and an interior or boundary position of the analysed point d.
///
/// Construction: a 2-D pattern is sampled in a parameter plane (u, v) with d at the origin, then
/// mapped onto the shape, whose feature (cylinder axis, sphere pole, saddle point, edge line,
/// corner apex) passes through d. The true normal at d is +z. Everything is deterministic: the
/// same PatchParams give bit-identical patches on every run (std::mt19937_64 streams, uniform
/// doubles made from its 64-bit output; the shape maps use std::sin / std::cos, so platforms whose
/// libm rounds differently may differ in the last bits).
///
/// Scales: h = PatchParams::spacing, L = Patch::half_width (the half-width of the neighbourhood
/// region, 2h for the paper's 5 x 5 grid; see PatchParams::curvature).

#include "onering/analysis/point_analysis.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace onering::synthetic {

enum class Shape : std::uint8_t { Flat, Cylinder, Sphere, Saddle, Edge, Corner };
enum class Pattern : std::uint8_t { Grid, Hexagonal, Contours, EvenRandom, Random };

/// Cylinder and sphere radius R = kRadiusPerHalfWidth * L / c (PatchParams::curvature).
inline constexpr double kRadiusPerHalfWidth = 1.5;

/// Every shape and every pattern, in declaration order (the paper's 6 x 5 test cases).
inline constexpr Shape kShapes[] = {Shape::Flat,   Shape::Cylinder, Shape::Sphere,
                                    Shape::Saddle, Shape::Edge,     Shape::Corner};
inline constexpr Pattern kPatterns[] = {Pattern::Grid, Pattern::Hexagonal, Pattern::Contours, Pattern::EvenRandom,
                                        Pattern::Random};

/// "flat", "cylinder", "sphere", "saddle", "edge", "corner".
std::string_view shape_name(Shape s);
/// "grid", "hex", "contours", "even", "random".
std::string_view pattern_name(Pattern p);
/// Inverse of shape_name; std::nullopt for anything else.
std::optional<Shape> parse_shape(std::string_view name);
/// Inverse of pattern_name; std::nullopt for anything else.
std::optional<Pattern> parse_pattern(std::string_view name);

/// The class the analysis should report at d: flat -> Flat, cylinder -> Ridge, sphere -> Bowl,
/// saddle -> Saddle, edge -> Edge, corner -> Corner (boundary cases are flagged separately,
/// Patch::on_boundary).
ShapeClass expected_class(Shape s);

struct PatchParams {
  Shape shape = Shape::Flat;
  Pattern pattern = Pattern::Grid;
  /// Dimensionless curvature c >= 0; 0 is flat, 1 clearly curved: the bowl model's curving angle
  /// alpha (section 5, atan(a max |q - d|) of the fit y = a x^2 + b) on the sphere is then 25-30
  /// degrees for every pattern, above the model's pi/8 threshold (c = 0.5: about 15 degrees).
  ///  - cylinder, sphere: radius R = kRadiusPerHalfWidth L / c = 1.5 L / c (the true normal turns
  ///    by 2/3 rad over the distance L);  saddle: z = (u^2 - v^2) / (2 R), the same |curvatures|;
  ///  - edge: the two faces' normals are c * 90 degrees apart (c = 1: a cube edge), \pre c < 2;
  ///  - corner: three faces whose adjacent normals are c * 90 degrees apart (c = 1: a cube
  ///    corner), \pre c < 4/3.
  /// Cylinder and sphere must not wrap: the sample's largest |u| / R (cylinder) or geodesic
  /// distance / R (sphere) must stay below pi (c = 1 stays below 1.7 for every pattern, c = 2
  /// wraps the boundary cases).
  double curvature = 1.0;
  /// >= 0, the paper uses 0..1: each sample slides along the surface by up to
  /// tangential_noise * spacing / 2 (its (u, v) moves uniformly in a disk of that radius). Not
  /// applied to d unless tangential_noise_at_d.
  double tangential_noise = 0;
  /// >= 0, the paper uses 0..1: each sample (d included) moves along its true normal uniformly
  /// in [-1, 1] * normal_noise * width / 10, width = 2 L.
  double normal_noise = 0;
  /// d on the side of the sample instead of its centre: the sample then lies in the half-plane
  /// v >= 0 of d (the edge line, the cylinder axis and the middle contour run across that side, so
  /// both edge faces and all three corner faces stay in view).
  bool boundary = false;
  /// Also slide d itself (it then leaves the edge line / corner apex; Patch::label is unchanged).
  bool tangential_noise_at_d = false;
  /// |Q|, \pre >= 1. For every pattern but Contours the sample is exactly d and its |Q| designed
  /// neighbours; the contour pattern has its own size (contour_samples * contour_count) and Q is
  /// its |Q| nearest samples (the paper's contour case may mean all 29 others: set 29).
  int neighbours = 24;
  /// Average sample spacing h > 0 (grid and hexagonal lattice constant, spacing along contours,
  /// sqrt(area per sample) of the random patterns).
  double spacing = 1.0;
  /// Contour pattern: contour_count parallel lines, contour_gap * h apart, of contour_samples
  /// samples h apart.
  int contour_samples = 10;
  int contour_count = 3;
  double contour_gap = 4.0;
  /// EvenRandom: the dart-throwing minimum distance between samples, in spacings, \pre 0 < x < 1.
  double min_distance = 0.8;
  std::uint64_t seed = 1;
};

/// One sample of the test suite: shape, pattern, curvature, the two noise levels, |Q|, the seed
/// and the position of d; every other field at its default.
PatchParams sample_params(Shape shape, Pattern pattern, double curvature, double tangential_noise, double normal_noise,
                          int neighbours, std::uint64_t seed, bool boundary = false);

struct Patch {
  Eigen::Vector3d d = Eigen::Vector3d::Zero();        ///< the point analysed (= points[centre_index])
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< its true unit normal
  /// Its PatchParams::neighbours nearest other samples (3-D distance of the final, noisy points),
  /// nearest first, ties broken by index. neighbour_indices[j] is the index of neighbours[j] in points.
  std::vector<Eigen::Vector3d> neighbours;
  std::vector<std::uint32_t> neighbour_indices;
  ShapeClass label = ShapeClass::Flat;  ///< expected_class(shape)
  bool on_boundary = false;             ///< PatchParams::boundary
  /// The whole sample, N points (d included, at centre_index), and the N true unit normals of the
  /// surface points they were made from (before normal noise), consistently oriented: +z at d,
  /// outward on the sphere and cylinder. They face away from d's only where the sphere or
  /// cylinder turns by more than 90 degrees (|u| or geodesic distance > pi R / 2: boundary cases
  /// with c >~ 1).
  std::vector<Eigen::Vector3d> points, normals;
  /// N parameter coordinates (after tangential noise; d at the origin unless it was moved).
  std::vector<Eigen::Vector2d> uv;
  /// N classes of the surface piece each sample lies on: Ridge / Bowl / Saddle / Flat for the smooth
  /// shapes; for edge and corner Flat on a face, Edge on the edge line (within 1e-9 h of it),
  /// Corner at the apex.
  std::vector<ShapeClass> labels;
  std::size_t centre_index = 0;
  double half_width = 0;  ///< L: (sqrt(|Q| + 1) - 1) h / 2, contours: half the larger side of the pattern
};

/// Builds one test case. Throws onering::ParameterError for parameters outside their documented
/// ranges (negative noise, spacing <= 0, neighbours < 1 or more than the contour pattern holds,
/// curvature out of range or large enough to wrap the cylinder or sphere).
Patch make_patch(const PatchParams& params);

/// A point of a shape's surface, the map make_patch uses.
struct SurfacePoint {
  Eigen::Vector3d position;
  Eigen::Vector3d normal;  ///< unit, +z at the origin; the average of the faces' on edges and apexes
  ShapeClass label;        ///< as Patch::labels
};

/// Maps parameter coordinates (u, v) onto `shape` with dimensionless `curvature` c and half-width
/// L = `half_width` (PatchParams::curvature):
///  - flat (u, v, 0); cylinder (R sin(u/R), v, R cos(u/R) - R), axis along v, arc length kept;
///  - sphere: the geodesic polar map about its pole (0, 0, 0), centre (0, 0, -R);
///  - saddle: the graph z = (u^2 - v^2) / (2 R);
///  - edge: edge line along v, faces u < 0 and u > 0 folded down, arc length kept;
///  - corner: apex at the origin; the plane's three 120-degree sectors between the rays at 30, 150
///    and 270 degrees map onto the three faces (distance to the apex kept, angle scaled by the
///    face's opening / 120 degrees).
/// All but the saddle are contractions: 3-D distances never exceed parameter distances. Points
/// within `feature_tolerance` of the edge line or an edge ray get the Edge label and the normalised
/// average of the two faces' normals, within it of the apex the Corner label and the average of
/// all three.
/// \pre curvature and half_width as in make_patch (not checked here).
SurfacePoint surface_point(Shape shape, double curvature, double half_width, const Eigen::Vector2d& uv,
                           double feature_tolerance = 1e-9);

}  // namespace onering::synthetic
