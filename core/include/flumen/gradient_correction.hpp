// The kernel-gradient correction matrices L_i, as a stage that asks for them reads them.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "flumen/component.hpp"
#include "flumen/particle_store.hpp"
#include "flumen/types.hpp"

namespace flumen {

// Rows of L_i (Randles & Libersky 1996; Bonet & Lok 1999): vector fields written in phase
// `state` by correction.kernel_gradient; the identity where the correction fell back.
inline constexpr std::array<const char*, 3> kGradientCorrectionRows = {
    "gradient_correction_x", "gradient_correction_y", "gradient_correction_z"};

// The rows of L_i as one stage reads them.
template <int D>
struct GradientCorrectionRows {
  std::array<Reading<VectorField>, D> rows;
};

// Declares that the stage reads L_i: the scene must then name correction.kernel_gradient,
// or the plan is refused naming the field it misses.
template <int D>
GradientCorrectionRows<D> read_gradient_correction(StageBuilder<D>& stage) {
  GradientCorrectionRows<D> r;
  for (int k = 0; k < D; ++k) r.rows[k] = stage.reads_vector(kGradientCorrectionRows[k]);
  return r;
}

// L_i resolved for one stage call: corrected(i, g) = L_i g.
template <int D>
class GradientCorrectionView {
 public:
  GradientCorrectionView(const StepContext<D>& c, const GradientCorrectionRows<D>& r) {
    for (int k = 0; k < D; ++k) rows_[k] = c[r.rows[k]];
  }
  Eigen::Matrix<double, D, D> matrix(std::size_t i) const {
    Eigen::Matrix<double, D, D> L;
    for (int r = 0; r < D; ++r) L.row(r) = rows_[r][i].transpose();
    return L;
  }

 private:
  std::array<std::span<const Vec<D>>, D> rows_;
};

}  // namespace flumen
