#pragma once
// Validation functions with closed-form Sobol' indices (docs/model.md X16): a gsa
// study with "model": "ishigami" or {"sobol_g": [a_1, ...]} evaluates them instead
// of a simulation, so users and tests can check the estimators.
//
//   Ishigami:  y = sin x1 + a sin^2 x2 + b x3^4 sin x1 on [-pi, pi]^3 (a = 7, b = 0.1)
//   G:         y = prod_i (|4 x_i - 2| + a_i) / (1 + a_i) on [0, 1]^d

#include <vector>

namespace famvr {

inline constexpr double kIshigamiA = 7.0;
inline constexpr double kIshigamiB = 0.1;

double Ishigami(double x1, double x2, double x3, double a = kIshigamiA, double b = kIshigamiB);
double SobolG(const double* x, const std::vector<double>& a);

struct ClosedFormIndices {
  std::vector<double> S1;
  std::vector<double> ST;
};

/// Ishigami: V1 = b pi^4 / 5 + b^2 pi^8 / 50 + 1/2, V2 = a^2 / 8, V13 = 8 b^2 pi^8 / 225,
/// V = a^2 / 8 + b pi^4 / 5 + b^2 pi^8 / 18 + 1/2; S = (V1, V2, 0) / V,
/// ST = (V1 + V13, V2, V13) / V  ((0.3139, 0.4424, 0), (0.5576, 0.4424, 0.2437) for a = 7, b = 0.1).
ClosedFormIndices IshigamiIndices(double a = kIshigamiA, double b = kIshigamiB);

/// G: V_i = 1 / (3 (1 + a_i)^2), V = prod (1 + V_i) - 1, S_i = V_i / V,
/// ST_i = V_i prod_{j != i} (1 + V_j) / V.
ClosedFormIndices SobolGIndices(const std::vector<double>& a);

}  // namespace famvr
