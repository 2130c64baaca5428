// basin/core/log_math.hpp — arithmetic in the log domain.
//
// Densities in basin are evaluated as logarithms: products of experts become sums, and a
// kernel set's density is a log-sum-exp over its kernels, which neither underflows for
// far-away queries nor overflows for concentrated kernels.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

namespace basin {

constexpr double kLogZero = -std::numeric_limits<double>::infinity();

/// log(exp(a) + exp(b)), exact when either is −∞.
inline double log_add_exp(double a, double b) {
  if (a == kLogZero) return b;
  if (b == kLogZero) return a;
  return a > b ? a + std::log1p(std::exp(b - a)) : b + std::log1p(std::exp(a - b));
}

/// log Σ exp(x_i); −∞ for an empty range or when every term is −∞.
template <typename It>
double log_sum_exp(It first, It last) {
  double m = kLogZero;
  for (It it = first; it != last; ++it) m = *it > m ? *it : m;
  if (m == kLogZero || !std::isfinite(m)) return m;
  double s = 0.0;
  for (It it = first; it != last; ++it) s += std::exp(*it - m);
  return m + std::log(s);
}

inline double log_sum_exp(const std::vector<double>& x) { return log_sum_exp(x.begin(), x.end()); }

/// Streaming log-sum-exp: add terms one at a time, read the total at any point.
class LogSumExp {
 public:
  void add(double x) {
    if (x == kLogZero) return;
    if (x <= max_) {
      sum_ += std::exp(x - max_);
    } else {
      sum_ = sum_ * std::exp(max_ - x) + 1.0;
      max_ = x;
    }
  }
  double value() const { return max_ == kLogZero ? kLogZero : max_ + std::log(sum_); }

 private:
  double max_ = kLogZero;
  double sum_ = 0.0;
};

}  // namespace basin
