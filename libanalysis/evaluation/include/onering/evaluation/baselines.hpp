#pragma once
/// \file baselines.hpp
/// The fitting estimators the paper compares against (section 7): an SVD plane fit
/// (Mitra & Nguyen 2003) and quadratic and cubic height-field fits (Vanco & Brunnett 2007),
/// each optionally followed by one round of normal-based re-weighting. One interface for all.

#include "onering/core/knn_index.hpp"
#include "onering/core/run_control.hpp"

#include <Eigen/Core>

#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace onering {

enum class BaselineMethod : std::uint8_t { Svd, Quadratic, Cubic };

/// "svd", "quadratic", "cubic".
std::string_view method_name(BaselineMethod m);
/// Parses "svd" / "quadratic" / "cubic"; std::nullopt for anything else.
std::optional<BaselineMethod> parse_baseline_method(std::string_view name);

struct BaselineParams {
  BaselineMethod method = BaselineMethod::Svd;
  /// Neighbours besides the point itself; the fit uses k + 1 points (the point is included).
  std::size_t k = 25;
  /// Rounds of normal-based re-weighting after the unweighted fit (the paper's table 1 uses one
  /// round for SVD and quadratic). Neighbour j of point i gets weight
  /// exp(-((1 - |n_i . n_j|) / reweight_sigma)^2) from the previous round's normals.
  int reweight_rounds = 0;
  double reweight_sigma = 0.1;
};

/// Unit normal at `d` from its neighbours (no re-weighting), with optional per-neighbour weights
/// (`weights` empty or one per neighbour; the point d itself has weight 1).
/// Degenerate input (fewer than 2 neighbours, all collinear, or an ill-posed height field)
/// falls back to the SVD normal, and to (0,0,1) when even that is undefined. Never NaN.
/// Sign: the normal's largest-magnitude component is positive.
Eigen::Vector3d fit_normal(BaselineMethod method, const Eigen::Vector3d& d, std::span<const Eigen::Vector3d> neighbours,
                           std::span<const double> weights = {});

/// Normals of every point of `points` with neighbourhoods `knn` (rows exclude the point itself;
/// only the first params.k columns are used). Parallel; identical for any thread count.
/// \pre knn.size() == points.size() and knn.k >= params.k.
std::vector<Eigen::Vector3d> baseline_normals(std::span<const Eigen::Vector3d> points, const KnnTable& knn,
                                              const BaselineParams& params, const RunControl& control = {});

}  // namespace onering
