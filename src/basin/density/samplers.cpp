#include "basin/density/samplers.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>

namespace basin::density {
namespace {

detail::ZigguratTables make_tables() {
  detail::ZigguratTables t;
  constexpr int n = detail::ZigguratTables::kLayers;
  const double r = 3.6541528853610088;  // Marsaglia & Tsang's r for 256 layers
  const auto f = [](double x) { return std::exp(-0.5 * x * x); };
  t.r = r;
  t.v = r * f(r) + std::sqrt(M_PI / 2.0) * std::erfc(r / std::sqrt(2.0));  // each layer's area
  t.x[0] = t.v / f(r);
  t.x[1] = r;
  for (int i = 1; i < n - 1; ++i) t.x[i + 1] = std::sqrt(-2.0 * std::log(t.v / t.x[i] + f(t.x[i])));
  t.x[n] = 0.0;
  for (int i = 0; i <= n; ++i) t.f[i] = f(t.x[i]);
  t.top_area = t.x[n - 1] * (1.0 - t.f[n - 1]);
  return t;
}

}  // namespace

namespace detail {
const ZigguratTables& ziggurat_tables() {
  static const ZigguratTables tables = make_tables();
  return tables;
}
}  // namespace detail

// --- ThetaSampler ----------------------------------------------------------------------

ThetaSampler::ThetaSampler(double kappa) : kappa_(kappa) {
  if (!(kappa > 0.0) || !std::isfinite(kappa)) {
    std::ostringstream s;
    s.precision(17);
    s << "ThetaSampler: kappa must be positive and finite, got " << kappa;
    throw std::invalid_argument(s.str());
  }
  // Wood (1994) for S^{m−1}, m = 4, as sample_theta (kernels.cpp).
  constexpr double m1 = 3.0;
  b_ = m1 / (2.0 * kappa + std::sqrt(4.0 * kappa * kappa + m1 * m1));
  one_minus_x0_ = 2.0 * b_ / (1.0 + b_);
  x0_ = (1.0 - b_) / (1.0 + b_);
  one_minus_x0_sq_ = one_minus_x0_ * (1.0 + x0_);
  log_one_minus_x0_sq_ = std::log(one_minus_x0_) + std::log1p(x0_);
}

// --- FeatureSampler ----------------------------------------------------------------------

FeatureSampler::FeatureSampler(const FeatureDensity& density)
    : density_(density), cumulative_(density.weights().size()), theta_(density.bandwidth().kappa) {
  std::partial_sum(density.weights().begin(), density.weights().end(), cumulative_.begin());
}

std::size_t FeatureSampler::pick(double u) const {
  const double target = u * cumulative_.back();
  std::size_t j = static_cast<std::size_t>(std::upper_bound(cumulative_.begin(), cumulative_.end(), target) -
                                           cumulative_.begin());
  if (j >= cumulative_.size()) {  // rounded up to the total: the last kernel with weight
    j = cumulative_.size() - 1;
    while (j > 0 && cumulative_[j] == cumulative_[j - 1]) --j;
  }
  return j;
}

}  // namespace basin::density
