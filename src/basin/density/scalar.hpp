// basin/density/scalar.hpp — the plain value of a scalar that may be an autodiff type.
//
// Densities are evaluated both with double and, inside optimiser costs, with dual numbers
// such as ceres::Jet<double, N> (value in member `.a`, derivatives in `.v`). Decisions that
// must not be differentiated — which grid cells to visit, which kernels lie beyond the
// cut-off, the shift of a log-sum-exp — are taken on the value:
//
//   scalar_value(3.0) == 3.0
//   scalar_value(jet) == jet.a,   scalar_value(jet_of_jets) == jet_of_jets.a.a
//
// Any type with a public member `a` (recursively) works; this header does not include Ceres.
#pragma once

#include <type_traits>
#include <utility>

namespace basin {

inline double scalar_value(double x) { return x; }
inline double scalar_value(float x) { return static_cast<double>(x); }
inline double scalar_value(long double x) { return static_cast<double>(x); }

/// A dual number's value: `x.a`, unwrapped until a floating-point value remains.
template <typename T, typename = decltype(std::declval<const T&>().a)>
double scalar_value(const T& x) {
  return scalar_value(x.a);
}

}  // namespace basin
