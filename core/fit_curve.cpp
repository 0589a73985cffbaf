#include "core/fit_curve.h"

#include <stdexcept>
#include <string>

namespace famvr {

std::string_view FitModelName(FitModel model) {
  switch (model) {
    case FitModel::kPolynomial:
      return "polynomial";
    case FitModel::kLogarithmic:
      return "log";
  }
  return "unknown";
}

FitCurve FitCurve::Polynomial(std::span<const double> coefficients) {
  if (coefficients.empty() || coefficients.size() > static_cast<size_t>(kMaxCoefficients)) {
    throw std::invalid_argument("a polynomial fit needs 1 to " + std::to_string(kMaxCoefficients) +
                                " coefficients, got " + std::to_string(coefficients.size()));
  }
  FitCurve fit;
  fit.model_ = FitModel::kPolynomial;
  fit.size_ = static_cast<int>(coefficients.size());
  for (size_t k = 0; k < coefficients.size(); ++k) {
    if (!std::isfinite(coefficients[k])) {
      throw std::invalid_argument("polynomial coefficient " + std::to_string(k) + " is not finite");
    }
    fit.coefficients_[k] = coefficients[k];
  }
  return fit;
}

FitCurve FitCurve::Logarithmic(double c1, double c2) {
  if (!std::isfinite(c1) || !std::isfinite(c2) || !(c2 > 0.0)) {
    throw std::invalid_argument("a logarithmic fit needs finite c1 and c2 > 0, got c1 = " + std::to_string(c1) +
                                ", c2 = " + std::to_string(c2));
  }
  FitCurve fit;
  fit.model_ = FitModel::kLogarithmic;
  fit.size_ = 2;
  fit.coefficients_[0] = c1;
  fit.coefficients_[1] = c2;
  return fit;
}

double FitCurve::Derivative(double p) const {
  if (model_ == FitModel::kLogarithmic) {
    const double c1 = coefficients_[0], c2 = coefficients_[1];
    return c1 / (c2 + p);
  }
  // d/dp sum c_k p^k = sum k c_k p^(k-1), Horner.
  double dy = 0.0;
  for (int k = size_ - 1; k >= 1; --k) dy = dy * p + k * coefficients_[k];
  return dy;
}

FitCurve FitCurve::Scaled(double factor) const {
  FitCurve scaled = *this;
  if (model_ == FitModel::kLogarithmic) {
    scaled.coefficients_[0] *= factor;
  } else {
    for (int k = 0; k < size_; ++k) scaled.coefficients_[k] *= factor;
  }
  return scaled;
}

}  // namespace famvr
