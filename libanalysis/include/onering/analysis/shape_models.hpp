#pragma once
/// \file shape_models.hpp
/// Section 5: the smooth shape models (flat, bowl, ridge, saddle) fitted to Q given the normal,
/// with the fall-off weights of eqs. 6-7 and d included.
///
/// Scores are on one scale (docs/decisions.md, "Shape-model scale"): the weighted RMS residual
/// divided by l_a, the mean neighbour distance, plus the model's penalties. A good fit scores
/// about 0.001, a tolerable one 0.2; the score grows linearly with noise.

#include "onering/analysis/neighbourhood.hpp"
#include "onering/analysis/params.hpp"
#include "onering/analysis/point_analysis.hpp"

#include <Eigen/Core>

#include <array>
#include <limits>
#include <span>

namespace onering {

/// The smooth models, in the order of ShapeClass.
enum class SmoothModel : std::uint8_t { Flat = 0, Ridge = 1, Bowl = 2, Saddle = 3 };
inline constexpr int kSmoothModelCount = 4;

/// One fitted model.
struct ModelFit {
  double score = std::numeric_limits<double>::infinity();     ///< e_s (infinity: not fitted)
  double residual = std::numeric_limits<double>::infinity();  ///< e_s without the model's penalties
  double alpha = 0;  ///< curving angle alpha of section 5, radians (0 for flat)
  int side = 1;      ///< +1: the surface curves away below the tangent plane (n points to the convex side); -1: above
};

/// All smooth models at one normal.
struct ShapeFit {
  std::array<ModelFit, kSmoothModelCount> model;
  Eigen::Vector3d ridge_direction = Eigen::Vector3d::Zero();  ///< the flush direction t of the ridge fit
  SmoothModel best = SmoothModel::Flat;

  [[nodiscard]] const ModelFit& of(SmoothModel m) const { return model[static_cast<std::size_t>(m)]; }
  [[nodiscard]] double best_score() const { return of(best).score; }
  /// The smallest residual of any fitted model: how far Q is from the best explanation of it,
  /// whatever its curving (the noise the confidence uses).
  [[nodiscard]] double min_residual() const;
  /// alpha of the winning model; for flat, alpha of the best curved model (section 5, "Feature size").
  [[nodiscard]] double feature_size() const;
};

/// Which model families to fit (the early pass of section 3 may rule some out).
using ModelMask = std::array<bool, kSmoothModelCount>;
inline constexpr ModelMask kAllSmoothModels{true, true, true, true};

/// Fits the smooth models to the neighbourhood `q` given the unit normal `n`.
/// `extra_ridge_directions` (unit, in any direction; projected to the tangent plane) are tried
/// besides direction 1 of section 5, keeping the best (section 5 directions 2 and 3).
ShapeFit fit_shape_models(const Neighbourhood& q, const Eigen::Vector3d& n, const AnalysisParams& params,
                          const ModelMask& mask = kAllSmoothModels,
                          std::span<const Eigen::Vector3d> extra_ridge_directions = {});

}  // namespace onering
