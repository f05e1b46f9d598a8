#pragma once
/// \file solids.hpp
/// Closed triangle meshes of known genus for the repair and reconstruction tests and benches:
/// a torus (genus 1), a plate with two holes (genus 2), spheres (genus 0). Faces wind
/// counter-clockwise seen from outside.

#include "onering/core/mesh.hpp"

#include <Eigen/Core>

#include <string_view>

namespace onering::evaluation {

/// The torus of radii R > r > 0 about the z axis, nu x nv quads split into triangles.
TriangleSoup torus_mesh(double R, double r, int nu = 96, int nv = 48);

/// An icosphere: the icosahedron subdivided `levels` times and projected onto the sphere.
TriangleSoup sphere_mesh(const Eigen::Vector3d& centre, double radius, int levels = 4);

/// A 5 x 3 x 1 slab with two 1 x 1 square holes through it (at x in [1, 2] and [3, 4], y in
/// [1, 2]): a closed polyhedron of genus 2, faces of at most `cell` on a side.
TriangleSoup plate_with_two_holes(double cell = 0.25);

/// Both soups in one (b's indices shifted).
TriangleSoup merge_soups(const TriangleSoup& a, const TriangleSoup& b);

/// "torus", "genus2" or "two-spheres" (the repair issue's shapes); an empty soup for other names.
TriangleSoup named_solid(std::string_view name);

}  // namespace onering::evaluation
