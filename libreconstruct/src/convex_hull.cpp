// The convex hull of the sphere points by Qhull (convex_hull.hpp). The only file that includes
// Qhull; compiled as C++17 in an object library of its own (libreconstruct/CMakeLists.txt).

#include "onering/reconstruct/convex_hull.hpp"

#include "onering/core/error.hpp"

#include <libqhullcpp/Qhull.h>
#include <libqhullcpp/QhullError.h>
#include <libqhullcpp/QhullFacetList.h>
#include <libqhullcpp/QhullPoint.h>
#include <libqhullcpp/QhullVertexSet.h>

#include <algorithm>
#include <sstream>
#include <utility>

namespace onering {

namespace {

// One Qhull run; false (and the message) when Qhull throws.
bool run(const std::vector<double>& xyz, int n, const char* options, SphereHull& out, std::string& error) {
  orgQhull::Qhull qh;  // a fresh object per run: a second runQhull on one object throws
  std::ostringstream messages;
  qh.setErrorStream(&messages);
  qh.setOutputStream(&messages);
  try {
    qh.runQhull("onering sphere", 3, n, xyz.data(), options);
  } catch (const orgQhull::QhullError& e) {
    error = e.what();
    return false;
  }
  out.faces.clear();
  out.faces.reserve(static_cast<std::size_t>(qh.facetCount()));
  for (const orgQhull::QhullFacet& f : qh.facetList()) {
    if (!f.isGood()) continue;
    const orgQhull::QhullVertexSet vs = f.vertices();
    if (vs.size() != 3) {
      error = "a facet with " + std::to_string(vs.size()) + " vertices";
      return false;
    }
    // Input indices are the points' ids, not the vertices' own (DEPENDENCIES.md).
    auto a = static_cast<std::uint32_t>(vs[0].point().id());
    auto b = static_cast<std::uint32_t>(vs[1].point().id());
    auto c = static_cast<std::uint32_t>(vs[2].point().id());
    if (f.isTopOrient()) std::swap(b, c);  // then counter-clockwise about the outward normal
    out.faces.push_back({a, b, c});
  }
  out.options = options;
  return true;
}

}  // namespace

SphereHull sphere_hull(const std::vector<Eigen::Vector3d>& points) {
  const int n = static_cast<int>(points.size());
  std::vector<double> xyz;
  xyz.reserve(3 * points.size());
  for (const Eigen::Vector3d& p : points) xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
  SphereHull hull;
  std::string error;
  if (!run(xyz, n, "Qt", hull, error)) {
    std::string second;
    hull.joggled = true;
    if (!run(xyz, n, "QJ", hull, second)) {
      const std::string first_line = second.substr(0, second.find('\n'));
      throw InputError("the convex hull of the sphere points failed: " + first_line);
    }
  }
  std::vector<char> used(points.size(), 0);
  for (const auto& f : hull.faces)
    for (const std::uint32_t v : f) used[v] = 1;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!used[i]) hull.missing.push_back(static_cast<std::uint32_t>(i));
  return hull;
}

}  // namespace onering
