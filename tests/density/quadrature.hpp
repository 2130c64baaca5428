// Quadrature helpers for the density tests (test-only).
#pragma once

#include <cmath>
#include <utility>
#include <vector>

namespace basin::density::testing {

constexpr double kPi = 3.14159265358979323846;

/// Gauss–Legendre nodes and weights on [a, b] (Newton on the Legendre recurrence).
inline std::vector<std::pair<double, double>> gauss_legendre(int n, double a, double b) {
  std::vector<std::pair<double, double>> out(n);
  for (int i = 0; i < n; ++i) {
    double x = std::cos(kPi * (i + 0.75) / (n + 0.5));
    double dp = 0.0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    const double w = 2.0 / ((1.0 - x * x) * dp * dp);
    out[i] = {0.5 * (a + b) + 0.5 * (b - a) * x, 0.5 * (b - a) * w};
  }
  return out;
}

/// Composite Gauss–Legendre: `panels` panels of `n` nodes over each interval of `breaks`.
inline std::vector<std::pair<double, double>> composite_gauss(const std::vector<double>& breaks, int panels, int n) {
  std::vector<std::pair<double, double>> out;
  for (std::size_t s = 0; s + 1 < breaks.size(); ++s) {
    const double h = (breaks[s + 1] - breaks[s]) / panels;
    for (int p = 0; p < panels; ++p) {
      const auto nodes = gauss_legendre(n, breaks[s] + p * h, breaks[s] + (p + 1) * h);
      out.insert(out.end(), nodes.begin(), nodes.end());
    }
  }
  return out;
}

}  // namespace basin::density::testing
