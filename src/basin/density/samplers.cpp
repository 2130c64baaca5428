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
    : density_(density), theta_(density.bandwidth().kappa) {
  // Vose's construction: slots scaled to mean 1, small ones topped up from large ones.
  const std::vector<double>& w = density.weights();  // normalised
  const std::size_t n = w.size();
  keep_.assign(n, 1.0);
  alias_.resize(n);
  std::vector<double> scaled(n);
  std::vector<std::uint32_t> small, large;
  for (std::size_t i = 0; i < n; ++i) {
    alias_[i] = static_cast<std::uint32_t>(i);
    scaled[i] = w[i] * static_cast<double>(n);
    (scaled[i] < 1.0 ? small : large).push_back(static_cast<std::uint32_t>(i));
  }
  while (!small.empty() && !large.empty()) {
    const std::uint32_t s = small.back(), l = large.back();
    small.pop_back();
    keep_[s] = scaled[s];
    alias_[s] = l;
    scaled[l] = (scaled[l] + scaled[s]) - 1.0;
    if (scaled[l] < 1.0) {
      large.pop_back();
      small.push_back(l);
    }
  }
  // What is left is 1 up to rounding: kept always (a zero-weight slot left over, possible
  // only through rounding, takes the heaviest kernel).
  const auto heaviest = static_cast<std::uint32_t>(std::max_element(w.begin(), w.end()) - w.begin());
  for (std::uint32_t i : small) {
    keep_[i] = w[i] > 0 ? 1.0 : 0.0;
    if (w[i] == 0) alias_[i] = heaviest;
  }
}

}  // namespace basin::density
