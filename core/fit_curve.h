#pragma once
// Empirical fits of the actuator versus pressure (docs/model.md section 2-3):
// the blocked force F_fit(P) [N] and the free strain eps_fit(P) [-].

#include <array>
#include <cmath>
#include <span>
#include <string_view>

namespace famvr {

/// Functional form of a fit y(P), P in Pa.
enum class FitModel {
  /// y(P) = sum_k c_k P^k, coefficients in ascending powers.
  kPolynomial,
  /// y(P) = c1 * ln(1 + P / c2) (free-strain form, c2 > 0).
  kLogarithmic,
};

std::string_view FitModelName(FitModel model);

/// A fit of one actuator property versus pressure, held by value (fixed-size
/// storage, so copying or evaluating it never allocates). Evaluation is
/// templated on the scalar type so ceres::Jet can differentiate through it,
/// both with respect to the pressure and (see EvaluateFit) to the coefficients.
class FitCurve {
 public:
  static constexpr int kMaxCoefficients = 8;

  FitCurve() = default;  ///< the zero polynomial
  /// Polynomial with coefficients in ascending powers of P [Pa]. Throws
  /// std::invalid_argument for an empty or too long list or a non-finite value.
  static FitCurve Polynomial(std::span<const double> coefficients);
  /// y = c1 ln(1 + P / c2). Throws std::invalid_argument unless c2 > 0.
  static FitCurve Logarithmic(double c1, double c2);

  FitModel model() const { return model_; }
  int size() const { return size_; }
  std::span<const double> coefficients() const { return {coefficients_.data(), static_cast<size_t>(size_)}; }

  /// y(P).
  template <typename T>
  T operator()(const T& pressure_pa) const;
  /// dy/dP at P.
  double Derivative(double pressure_pa) const;
  /// y(P) and dy/dP in one pass (the pressure solve's Newton step). For a polynomial the
  /// value is Horner's y = (...(c_{n-1} p + c_{n-2}) p + ...) + c_0, the same arithmetic as
  /// operator(), with the derivative carried along (dy = dy p + y before each step).
  double ValueAndSlope(double pressure_pa, double* slope) const;
  /// dy/dP at P = 0 (used for the limit kappa_F(0), docs/model.md section 2).
  double SlopeAtZero() const { return Derivative(0.0); }

  /// The fit multiplied by a constant factor (controller scales s_F, s_eps,
  /// c_SF of docs/model.md section 7).
  FitCurve Scaled(double factor) const;

  /// Same model and coefficients (so the same function of P).
  bool operator==(const FitCurve&) const = default;

 private:
  FitModel model_ = FitModel::kPolynomial;
  int size_ = 1;  // default: the zero polynomial
  std::array<double, kMaxCoefficients> coefficients_{};
};

/// Horner evaluation of sum_k c[k] p^k with any scalar types for coefficients
/// and pressure (used by the fitter with Jet-valued coefficients).
template <typename C, typename T>
auto EvaluatePolynomial(const C* coefficients, int count, const T& p) {
  using R = decltype(coefficients[0] * p);
  R y = R(coefficients[count - 1]);
  for (int k = count - 2; k >= 0; --k) y = y * p + coefficients[k];
  return y;
}

/// c1 ln(1 + p / c2) with any scalar types.
template <typename C, typename T>
auto EvaluateLogarithmic(const C& c1, const C& c2, const T& p) {
  using std::log;
  return c1 * log(1.0 + p / c2);
}

template <typename T>
T FitCurve::operator()(const T& pressure_pa) const {
  if (model_ == FitModel::kLogarithmic) return T(EvaluateLogarithmic(coefficients_[0], coefficients_[1], pressure_pa));
  return T(EvaluatePolynomial(coefficients_.data(), size_, pressure_pa));
}

inline double FitCurve::ValueAndSlope(double pressure_pa, double* slope) const {
  if (model_ != FitModel::kPolynomial) {
    *slope = Derivative(pressure_pa);
    return (*this)(pressure_pa);
  }
  double y = coefficients_[size_ - 1];
  double dy = 0.0;
  for (int k = size_ - 1; k-- > 0;) {
    dy = dy * pressure_pa + y;
    y = y * pressure_pa + coefficients_[k];
  }
  *slope = dy;
  return y;
}

}  // namespace famvr
