#pragma once
/// Truncated Fourier basis of input perturbations (spec §3.2).

#include "pathdeform/types.hpp"

namespace pathdeform {

/// p = k (2 q + 1) functions e_i : [0, S] -> R^k, each nonzero in one input component:
/// the k constants, then for m = 1..q the k cosines cos(2 pi m s / S) and the k sines.
/// For k = 2 this is the paper's ordering e_1 .. e_{4q+2}.
class FourierBasis {
 public:
  FourierBasis(int k, int order);

  int k() const { return k_; }
  int order() const { return order_; }                ///< q
  int size() const { return k_ * (2 * order_ + 1); }  ///< p

  /// Input component that e_i drives (0-based i).
  int component(int i) const;
  /// Scalar value of e_i at s on [0, S].
  double value(int i, double s, double S) const;
  /// All p functions at s: out is k x p, column i = e_i(s).
  void evaluate(double s, double S, MatRef out) const;

 private:
  int k_, order_;
};

}  // namespace pathdeform
