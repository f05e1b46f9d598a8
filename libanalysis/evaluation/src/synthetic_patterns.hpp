#pragma once
// Private to the synthetic suite: the random streams and the 2-D sampling patterns of section 7.1
// (figure 5), in units of the spacing h with d at the origin.

#include "onering/evaluation/synthetic.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <vector>

namespace onering::synthetic::detail {

// Random numbers: std::mt19937_64 is specified bit for bit by the standard; the distributions of
// <random> are not, so uniform doubles are made here from the top 53 bits.
class Stream {
 public:
  Stream(std::uint64_t seed, std::uint64_t stream);
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform in the closed unit disk (rejection from the square: no trigonometry).
  Eigen::Vector2d in_unit_disk() {
    for (;;) {
      const Eigen::Vector2d w(uniform(-1, 1), uniform(-1, 1));
      if (w.squaredNorm() <= 1.0) return w;
    }
  }

 private:
  std::mt19937_64 engine_;
};

/// A pattern: sample positions and which of them is d.
struct Design {
  std::vector<Eigen::Vector2d> uv;
  std::size_t centre = 0;
};

/// The n lattice points nearest the origin (grid or hexagonal; interior or boundary selection).
Design lattice_design(bool hex, bool boundary, std::size_t n);
/// The paper's contour pattern (10 x 3 samples by default).
Design contour_design(const PatchParams& p);
/// n random samples; `even` keeps them at least min_distance apart (dart throwing).
Design random_design(bool even, bool boundary, std::size_t n, double min_distance, Stream& rng);

}  // namespace onering::synthetic::detail
