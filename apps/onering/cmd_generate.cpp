// onering generate SHAPE PATTERN -o OUT.ply: one synthetic test sample of section 7.1 as PLY, with
// the true normals, the true class of each point and a flag on the analysed point d.

#include "commands.hpp"

#include "onering/core/error.hpp"
#include "onering/core/io/point_io.hpp"
#include "onering/evaluation/synthetic.hpp"

#include <cstdio>

namespace onering::cli {

int run_generate(const GenerateOptions& o) {
  const auto shape = synthetic::parse_shape(o.shape);
  const auto pattern = synthetic::parse_pattern(o.pattern);
  if (!shape) throw ParameterError("unknown shape '" + o.shape + "' (flat, cylinder, sphere, saddle, edge, corner)");
  if (!pattern) throw ParameterError("unknown pattern '" + o.pattern + "' (grid, hex, contours, even, random)");
  synthetic::PatchParams pp = synthetic::sample_params(*shape, *pattern, o.curvature, o.tangential_noise,
                                                       o.normal_noise, o.neighbours, o.seed, o.boundary);
  pp.spacing = o.spacing;
  const synthetic::Patch patch = synthetic::make_patch(pp);

  const std::size_t n = patch.points.size();
  io::PointTable table;
  table.positions = &patch.points;
  table.normals = &patch.normals;
  io::ScalarColumn shape_col{"shape", io::ScalarColumn::Type::Int32, {}};
  io::ScalarColumn centre_col{"is_centre", io::ScalarColumn::Type::Int32, {}};
  for (std::size_t i = 0; i < n; ++i) {
    shape_col.values.push_back(static_cast<double>(patch.labels[i]));
    centre_col.values.push_back(i == patch.centre_index ? 1.0 : 0.0);
  }
  table.scalars = {std::move(shape_col), std::move(centre_col)};
  io::WriteOptions wo;
  wo.ascii = o.ascii;
  io::write_point_ply(o.output, table, wo);
  std::printf(
      "wrote %zu points (%s, %s, %s, curvature %g, noise %g tangential / %g normal) to %s; d is vertex %zu, "
      "its %zu nearest neighbours form Q\n",
      n, o.shape.c_str(), o.pattern.c_str(), o.boundary ? "boundary" : "interior", o.curvature, o.tangential_noise,
      o.normal_noise, o.output.string().c_str(), patch.centre_index, patch.neighbours.size());
  return kOk;
}

}  // namespace onering::cli
