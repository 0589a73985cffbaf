#include "studies/gsa/test_functions.h"

#include <cmath>
#include <numbers>

namespace famvr {

double Ishigami(double x1, double x2, double x3, double a, double b) {
  const double s2 = std::sin(x2);
  const double x3_2 = x3 * x3;
  return std::sin(x1) * (1.0 + b * x3_2 * x3_2) + a * s2 * s2;
}

double SobolG(const double* x, const std::vector<double>& a) {
  double y = 1.0;
  for (size_t i = 0; i < a.size(); ++i) y *= (std::fabs(4.0 * x[i] - 2.0) + a[i]) / (1.0 + a[i]);
  return y;
}

ClosedFormIndices IshigamiIndices(double a, double b) {
  const double pi4 = std::pow(std::numbers::pi, 4);
  const double pi8 = pi4 * pi4;
  const double v1 = b * pi4 / 5.0 + b * b * pi8 / 50.0 + 0.5;
  const double v2 = a * a / 8.0;
  const double v13 = 8.0 * b * b * pi8 / 225.0;
  const double v = a * a / 8.0 + b * pi4 / 5.0 + b * b * pi8 / 18.0 + 0.5;
  return {{v1 / v, v2 / v, 0.0}, {(v1 + v13) / v, v2 / v, v13 / v}};
}

ClosedFormIndices SobolGIndices(const std::vector<double>& a) {
  std::vector<double> vi(a.size());
  double product = 1.0;
  for (size_t i = 0; i < a.size(); ++i) {
    vi[i] = 1.0 / (3.0 * (1.0 + a[i]) * (1.0 + a[i]));
    product *= 1.0 + vi[i];
  }
  const double v = product - 1.0;
  ClosedFormIndices r;
  for (size_t i = 0; i < a.size(); ++i) {
    r.S1.push_back(vi[i] / v);
    r.ST.push_back(vi[i] * (product / (1.0 + vi[i])) / v);
  }
  return r;
}

}  // namespace famvr
