#include "pathdeform/basis.hpp"

#include <cmath>
#include <stdexcept>

namespace pathdeform {

FourierBasis::FourierBasis(int k, int order) : k_(k), order_(order) {
  if (k < 1) throw std::invalid_argument("basis: k must be positive");
  if (order < 0) throw std::invalid_argument("basis: order must be non-negative");
}

// Index map of spec §3.2, generalised to k inputs: constants, then per m the k cosines and
// the k sines.
int FourierBasis::component(int i) const {
  if (i < k_) return i;
  return ((i - k_) % (2 * k_)) % k_;
}

double FourierBasis::value(int i, double s, double S) const {
  if (i < k_) return 1.0;
  const int j = i - k_;
  const int m = 1 + j / (2 * k_);
  const bool is_cos = (j % (2 * k_)) < k_;
  const double w = 2.0 * M_PI * m * s / S;
  return is_cos ? std::cos(w) : std::sin(w);
}

void FourierBasis::evaluate(double s, double S, MatRef out) const {
  out.setZero();
  for (int i = 0; i < size(); ++i) out(component(i), i) = value(i, s, S);
}

}  // namespace pathdeform
