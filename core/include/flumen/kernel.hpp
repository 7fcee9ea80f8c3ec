// Smoothing kernels: the interface the core evaluates in batches, and a helper to write one.
#pragma once

#include <cmath>
#include <span>

namespace flumen {

// A radial smoothing kernel W(r, h) = sigma_d / h^d w(r/h) of compact support kappa h.
// The core calls evaluate() once per block of neighbour pairs, never per pair.
class Kernel {
 public:
  virtual ~Kernel() = default;
  // kappa: the support radius in units of h.
  virtual double support_factor() const = 0;
  // W(r, h).
  virtual double value(double r, double h) const = 0;
  // F = (1/r) dW/dr, so that grad_i W_ij = F x_ij (finite as r -> 0).
  virtual double gradient_factor(double r, double h) const = 0;
  // Batch form: w[k] = W(r[k], h), f[k] = F(r[k], h). r and w may be the same storage:
  // read r[k] before writing w[k].
  virtual void evaluate(std::span<const double> r, double h, std::span<double> w,
                        std::span<double> f) const = 0;
};

// Implements Kernel from a shape: Shape provides kSupport, w(q), dw_over_q(q) = w'(q)/q
// (both zero for q >= kSupport), and the normalisation sigma for the dimension.
template <class Shape>
class RadialKernel final : public Kernel {
 public:
  RadialKernel(Shape shape, int dimension) : shape_(shape), dimension_(dimension) {
    sigma_ = shape_.sigma(dimension);
  }
  double support_factor() const override { return Shape::kSupport; }
  double value(double r, double h) const override {
    return sigma_ / std::pow(h, dimension_) * shape_.w(r / h);
  }
  double gradient_factor(double r, double h) const override {
    return sigma_ / std::pow(h, dimension_ + 2) * shape_.dw_over_q(r / h);
  }
  void evaluate(std::span<const double> r, double h, std::span<double> w,
                std::span<double> f) const override {
    const double inv_h = 1.0 / h;
    const double cw = sigma_ / std::pow(h, dimension_);
    const double cf = cw * inv_h * inv_h;
    for (std::size_t k = 0; k < r.size(); ++k) {
      const double q = r[k] * inv_h;
      w[k] = cw * shape_.w(q);
      f[k] = cf * shape_.dw_over_q(q);
    }
  }

 private:
  Shape shape_;
  int dimension_;
  double sigma_ = 0;
};

}  // namespace flumen
