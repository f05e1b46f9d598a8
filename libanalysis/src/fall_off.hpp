#pragma once
// Private: the fall-off polynomial that the bowl, ridge and saddle models of section 5 share.

#include "onering/analysis/params.hpp"
#include "onering/analysis/shape_models.hpp"

#include <span>

namespace onering {

/// The bowl polynomial y = a x^2 + b fitted by weighted least squares with a >= 0 (the bowl
/// curves away), d included as (0, 0) with weight 1; returns the model score (RMS residual / scale
/// + the alpha penalty) and alpha = atan(a * max abs(x)).
ModelFit fit_fall_off(std::span<const double> x, std::span<const double> y, std::span<const double> w, double scale,
                      const AnalysisParams& params);

}  // namespace onering
