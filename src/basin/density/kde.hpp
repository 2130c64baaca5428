// basin/density/kde.hpp — weighted kernel sets (Eq. 2) over the spaces basin needs.
//
//   pdf(x) = Σ_j w_j K(x | x_j, σ),   Σ_j w_j = 1                                  (Eq. 2)
//
// * FeatureDensity — R^3 × SO(3) × R^2: object models (Eq. 12) and contact models
//   (Eq. 16), with the marginal over r (Eq. 8) and sampling of (p, q) given r (Eq. 10).
// * PoseDensity    — R^3 × SO(3): query densities (Eq. 18).
// * VectorDensity  — R^D: the hand-configuration model (Eq. 17).
//
// The kernel K is that of kernels.hpp (Eq. 4–5): an isotropic Gaussian in position with
// standard deviation σ_p (metres), the antipodal von Mises–Fisher pair Θ with concentration
// κ = σ_q on unit quaternions, and an isotropic Gaussian in the descriptor with σ_r.
// Defaults (Bandwidth): σ_p = 5 mm, κ = 200, σ_r = 5 (1/m); cut-off 5 σ_p (Truncation).
//
// Conventions (see kernels.hpp for the details)
//   * Quaternions are Eigen's, stored (x, y, z, w); μᵀq is the plain 4-vector dot product.
//   * q ≡ −q. Densities are antipodally symmetric; samplers return either sign with
//     probability ½; kernel centres are kept with the sign they were given.
//   * Densities on SO(3) are with respect to the surface measure of S^3 (total 2π²), so
//     that a PoseDensity integrates to 1 over R^3 × S^3 and a FeatureDensity over
//     R^3 × S^3 × R^2. (As densities on R^3 × SO(3) their values would be twice as large.)
//   * Query quaternions are used as given (not renormalised): pass unit quaternions.
//
// All evaluation is in the log domain (log-sum-exp over kernels). Weights given to a
// constructor need not sum to one: they are normalised. Empty kernel sets, negative, NaN,
// infinite or all-zero weights, wrong sizes, non-finite kernel centres, kernel
// quaternions whose norm differs from 1 by more than 1e-6 (smaller drift is renormalised),
// and non-positive or non-finite bandwidths throw std::invalid_argument naming the value.
// Queries are not validated (they run inside optimiser costs): a NaN query gives NaN, a
// query infinitely far away −∞.
//
// Truncation. With `Truncation::cutoff_sigmas = n > 0`, kernels whose centre is farther
// than n·σ_p from the query position are skipped. Each skipped kernel's position factor is
// at most e^{−n²/2} (2πσ_p²)^{−3/2}, so the truncated density never exceeds the exact one
// and falls short of it by at most
//
//   0 ≤ pdf − pdf_n ≤ e^{−n²/2} (2πσ_p²)^{−3/2} Σ_{j skipped} w_j Θ(q | q_j) [N2(r | r_j)]
//                   ≤ e^{−n²/2} · sup_x K(x | ·)        (= truncation_bound(), Σ w_j ≤ 1)
//
// (n = 3: e^{−4.5} = 1.1e-2; n = 5: 3.7e-6 of a kernel's peak). The relative error is
// that divided by pdf, so it is small where the density is supported by nearby kernels and
// unbounded where it is not: beyond n σ_p from every kernel the truncated density is exactly
// zero (log −∞). n = 0 turns truncation off. Truncated evaluation visits the cells of a
// uniform grid over kernel positions (cell n σ_p / 2, built once on construction) that meet
// the ball of radius n σ_p around the query, kernels stored cell by cell.
//
// "Exact" (n = 0) means exact to rounding: every kernel is visited, but terms below e^{−60}
// of the largest seen before them in their vector lane are not exponentiated, nor are terms
// below e^{−700} of the largest (relative error ≤ K · 1e-26 for K kernels).
//
// Performance (double path): precomputed log weights and normalisers, kernels stored as
// structure-of-arrays in grid order, a 4-lane vectorised inner loop that exponentiates only
// the terms that matter, with a branch-free exponential (kde_eval.hpp; an AVX2 build is
// chosen at run time where the CPU has it, with bitwise identical results), no allocation
// per query. See benchmarks/bench_density.cpp.
//
// Thread safety: evaluation and sampling are const and may run concurrently (each caller
// brings its own Rng); evaluation allocates nothing (conditional sampling reuses a
// per-thread buffer).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "basin/core/pose.hpp"
#include "basin/core/rng.hpp"
#include "basin/density/scalar.hpp"

namespace basin::density {

/// A surface feature or a kernel centre x = (v, r), v = (p, q) (Eq. 3a, 11).
struct Feature {
  Pose pose;                               ///< v: position p (m) and orientation q
  Eigen::Vector2d r = Eigen::Vector2d::Zero();  ///< descriptor (principal curvatures, 1/m)
};

/// σ = (σ_p, σ_q, σ_r) of Eq. 3c.
struct Bandwidth {
  double position = 0.005;  ///< σ_p, metres
  double kappa = 200.0;     ///< σ_q, the vMF concentration κ
  double descriptor = 5.0;  ///< σ_r, descriptor units (1/m for curvatures)
};

struct Truncation {
  double cutoff_sigmas = 5.0;  ///< skip kernels beyond this many σ_p; 0 = exact
};

class PositionGrid;  // internal: uniform-grid index over kernel positions
namespace detail {
struct EvalQuery;  // kde_eval.hpp
}  // namespace detail

namespace detail {

/// Kernel centres in evaluation order (cell by cell of a position grid), structure of
/// arrays, each padded with kPadding zeros after the last kernel.
struct KernelArrays {
  static constexpr std::size_t kPadding = 4;
  std::vector<double> px, py, pz;      ///< positions
  std::vector<double> qx, qy, qz, qw;  ///< orientations (unit quaternions)
  std::vector<double> log_w;           ///< log of the normalised weights
  std::vector<double> r0, r1;          ///< descriptors (FeatureDensity only)
  std::size_t count = 0;               ///< number of kernels
  std::size_t size() const { return count; }
};

/// Index ranges [begin, end) of KernelArrays that may hold kernels within the cut-off of
/// one query.
struct CandidateRanges {
  static constexpr int kMax = 36;
  std::array<std::uint32_t, 2 * kMax> bounds;  // [begin, end) pairs; the first `count` are set
  int count = 0;
  void add(std::uint32_t begin, std::uint32_t end) {
    bounds[2 * count] = begin;
    bounds[2 * count + 1] = end;
    ++count;
  }
};

}  // namespace detail

/// Kernel set over R^3 × SO(3) × R^2.
class FeatureDensity {
 public:
  FeatureDensity(std::vector<Feature> kernels, std::vector<double> weights, Bandwidth bandwidth,
                 Truncation truncation = {});
  /// Equal weights 1/K (Eq. 12).
  FeatureDensity(std::vector<Feature> kernels, Bandwidth bandwidth, Truncation truncation = {});
  ~FeatureDensity();
  FeatureDensity(const FeatureDensity&);
  FeatureDensity& operator=(const FeatureDensity&);
  FeatureDensity(FeatureDensity&&) noexcept;
  FeatureDensity& operator=(FeatureDensity&&) noexcept;

  std::size_t size() const { return kernels_.size(); }
  const std::vector<Feature>& kernels() const { return kernels_; }
  const std::vector<double>& weights() const { return weights_; }  ///< normalised
  const Bandwidth& bandwidth() const { return bandwidth_; }
  const Truncation& truncation() const { return truncation_; }

  /// log pdf(p, q, r) (Eq. 2 with the kernel of Eq. 4), truncated as configured.
  double log_pdf(const Feature& x) const;
  /// log pdf(r), the marginal over pose (Eq. 8): log Σ_j w_j N2(r | r_j, σ_r). Never truncated.
  double log_marginal_descriptor(const Eigen::Vector2d& r) const;
  /// Normalised weights of the conditional pdf(p, q | r) (Eq. 10): w_j N2(r|r_j) / Σ, in the
  /// order of kernels(). r must be finite (else std::invalid_argument).
  std::vector<double> conditional_weights(const Eigen::Vector2d& r) const;
  /// A sample x ~ pdf: a kernel by weight, then its Gaussian position, Θ orientation and
  /// Gaussian descriptor.
  Feature sample(Rng& rng) const;
  /// A pose sample (p, q) ~ pdf(p, q | r) (Eq. 10): a kernel by conditional weight, then its
  /// Gaussian position and Θ orientation. r must be finite (else std::invalid_argument).
  Pose sample_pose_given_descriptor(const Eigen::Vector2d& r, Rng& rng) const;

  /// e^{−n²/2} · sup K: the bound on pdf − pdf_truncated stated above (0 when exact).
  double truncation_bound() const;

 private:
  void initialise(std::vector<double> weights);
  detail::CandidateRanges candidates(const Eigen::Vector3d& p) const;

  std::vector<Feature> kernels_;
  std::vector<double> weights_;
  std::vector<double> log_weights_;
  std::vector<double> cumulative_;  // running sums of weights_, for sampling
  Bandwidth bandwidth_;
  Truncation truncation_;
  std::unique_ptr<PositionGrid> grid_;
  detail::KernelArrays arrays_;
  double log_normaliser_ = 0.0;  // log of N3, Θ and N2 normalisers (with Θ's ½)
};

/// Kernel set over R^3 × SO(3) (query densities, Eq. 18).
///
///   Q(p, q) = Σ_j w_j N3(p | p_j, σ_p) Θ(q | q_j, κ)                               (Eq. 18)
class PoseDensity {
 public:
  PoseDensity(std::vector<Pose> kernels, std::vector<double> weights, double sigma_position,
              double kappa, Truncation truncation = {});
  ~PoseDensity();
  PoseDensity(const PoseDensity&);
  PoseDensity& operator=(const PoseDensity&);
  PoseDensity(PoseDensity&&) noexcept;
  PoseDensity& operator=(PoseDensity&&) noexcept;

  std::size_t size() const { return kernels_.size(); }
  const std::vector<Pose>& kernels() const { return kernels_; }
  const std::vector<double>& weights() const { return weights_; }  ///< normalised
  double sigma_position() const { return sigma_position_; }
  double kappa() const { return kappa_; }
  const Truncation& truncation() const { return truncation_; }

  /// log Q(s) for a pose s = (p, q).
  double log_pdf(const Pose& s) const;

  /// log Q(p, q) for any scalar T: double, or an autodiff type such as ceres::Jet (any type
  /// with a value member `.a`, see scalar.hpp, and the usual exp/log overloads). For double
  /// this is log_pdf(Pose). For dual numbers the discrete choices — the grid cells, the
  /// kernels within the cut-off, the log-sum-exp shift — are made on the value, and the
  /// result's derivatives are those of the (smooth) sum over the kernels kept. q is used as
  /// given, so the derivative with respect to q is that of Eq. 5 in R^4 (pair it with a
  /// quaternion manifold, e.g. ceres::EigenQuaternionManifold).
  template <typename T>
  T log_pdf(const Eigen::Matrix<T, 3, 1>& p, const Eigen::Quaternion<T>& q) const;

  /// log Q(p, q) and its gradient with respect to (p_x, p_y, p_z, q_x, q_y, q_z, q_w) (q in
  /// R^4, as given), in the vector code (kde_eval.hpp): the same value as log_pdf and the
  /// same derivative as log_pdf<T> with a dual number, to rounding. NaN queries give NaN and a
  /// zero gradient; −∞ (beyond every kernel's cut-off) a zero gradient.
  double log_pdf_and_gradient(const Eigen::Vector3d& p, const Eigen::Quaterniond& q,
                              Eigen::Matrix<double, 7, 1>& gradient) const;

  /// out[i] = densities[i]->log_pdf(*poses[i]) for i < n, the same values as one by one, but
  /// every density's kernels are requested from memory before the first sum, so that their
  /// cache misses overlap (one density per hand link, say).
  static void log_pdf_each(const PoseDensity* const* densities, const Pose* const* poses, std::size_t n, double* out);
  /// The same for log_pdf_and_gradient: out[i] and gradients[i] (7 each) for every i < n.
  static void log_pdf_and_gradient_each(const PoseDensity* const* densities, const Pose* const* poses, std::size_t n,
                                        double* out, Eigen::Matrix<double, 7, 1>* gradients);

  /// A sample s ~ Q: a kernel by weight, then its Gaussian position and Θ orientation.
  Pose sample(Rng& rng) const;

  /// e^{−n²/2} · sup K: the bound on Q − Q_truncated stated above (0 when exact).
  double truncation_bound() const;

 private:
  detail::CandidateRanges candidates(const Eigen::Vector3d& p) const;
  double log_pdf_value(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) const;
  /// The evaluation constants of a query at s.
  detail::EvalQuery query(const Pose& s) const;
  /// Every density's candidate ranges for its pose, each requested from memory (for the
  /// *_each evaluations); per-thread storage, valid until the next call on this thread.
  static const std::vector<detail::CandidateRanges>& request(const PoseDensity* const* densities,
                                                             const Pose* const* poses, std::size_t n);

  std::vector<Pose> kernels_;
  std::vector<double> weights_;
  std::vector<double> log_weights_;
  std::vector<double> cumulative_;
  double sigma_position_;
  double kappa_;
  Truncation truncation_;
  std::unique_ptr<PositionGrid> grid_;
  detail::KernelArrays arrays_;
  double log_normaliser_ = 0.0;      // log N3 normaliser + log C4(κ) − log 2
  double inv_two_sigma_sq_ = 0.0;    // 1 / (2σ_p²)
  double cutoff_sq_ = 0.0;           // (n σ_p)², +∞ when exact
};

/// Kernel set over R^D with an isotropic Gaussian kernel (Eq. 17). Always exact (the
/// configuration model has few kernels).
///
///   C(h) = Σ_j w_j N_D(h | h_j, σ)                                                  (Eq. 17)
class VectorDensity {
 public:
  VectorDensity(std::vector<Eigen::VectorXd> kernels, std::vector<double> weights, double sigma);

  std::size_t size() const { return kernels_.size(); }
  int dimension() const { return dimension_; }
  const std::vector<Eigen::VectorXd>& kernels() const { return kernels_; }
  const std::vector<double>& weights() const { return weights_; }  ///< normalised
  double sigma() const { return sigma_; }

  /// log C(x); x must have dimension() rows (else std::invalid_argument).
  double log_pdf(const Eigen::VectorXd& x) const;
  /// log C(x) for a column vector of any scalar (double or an autodiff type such as
  /// ceres::Jet); the log-sum-exp shift is taken on the value.
  template <typename Derived>
  typename Derived::Scalar log_pdf(const Eigen::MatrixBase<Derived>& x) const;

  Eigen::VectorXd sample(Rng& rng) const;

 private:
  std::vector<Eigen::VectorXd> kernels_;
  std::vector<double> weights_;
  std::vector<double> log_weights_;
  std::vector<double> cumulative_;
  Eigen::MatrixXd centres_;  // D × K, column j = kernels_[j]
  double sigma_;
  int dimension_ = 0;
  double log_normaliser_ = 0.0;
};

/// Index j with probability w_j (weights ≥ 0, not all zero; need not be normalised).
/// O(K); one uniform draw. Throws std::invalid_argument on empty, negative, NaN or
/// all-zero weights.
std::size_t sample_index(const std::vector<double>& weights, Rng& rng);

// ---------------------------------------------------------------------------------------
// Templated evaluation.

namespace detail {
[[noreturn]] void throw_dimension_mismatch(long rows, int dimension);
}  // namespace detail

template <typename T>
T PoseDensity::log_pdf(const Eigen::Matrix<T, 3, 1>& p, const Eigen::Quaternion<T>& q) const {
  if constexpr (std::is_same_v<T, double>) {
    return log_pdf_value(p, q);
  } else {
    using std::exp;
    using std::log;
    constexpr double kNegInf = -std::numeric_limits<double>::infinity();
    const Eigen::Vector3d p0(scalar_value(p.x()), scalar_value(p.y()), scalar_value(p.z()));
    const Eigen::Vector4d q0(scalar_value(q.x()), scalar_value(q.y()), scalar_value(q.z()), scalar_value(q.w()));
    if (p0.hasNaN() || q0.hasNaN()) return T(std::numeric_limits<double>::quiet_NaN());
    const detail::CandidateRanges ranges = candidates(p0);
    const detail::KernelArrays& k = arrays_;
    // Pass 1, on values: the shift m = max_j (log w_j − |p − p_j|²/2σ² + κ|μ_jᵀq|).
    double m = kNegInf;
    for (int r = 0; r < ranges.count; ++r) {
      for (std::uint32_t j = ranges.bounds[2 * r]; j < ranges.bounds[2 * r + 1]; ++j) {
        const double dx = p0.x() - k.px[j], dy = p0.y() - k.py[j], dz = p0.z() - k.pz[j];
        const double d2 = dx * dx + dy * dy + dz * dz;
        if (!(d2 <= cutoff_sq_)) continue;
        const double d = q0.x() * k.qx[j] + q0.y() * k.qy[j] + q0.z() * k.qz[j] + q0.w() * k.qw[j];
        const double t = k.log_w[j] - d2 * inv_two_sigma_sq_ + kappa_ * std::abs(d);
        if (t > m) m = t;
      }
    }
    if (m == kNegInf) return T(kNegInf);
    // Pass 2, in T: Σ_j w_j exp(−|p − p_j|²/2σ²) (e^{κd} + e^{−κd}), shifted by m (Eq. 18).
    T sum(0.0);
    for (int r = 0; r < ranges.count; ++r) {
      for (std::uint32_t j = ranges.bounds[2 * r]; j < ranges.bounds[2 * r + 1]; ++j) {
        const double dx = p0.x() - k.px[j], dy = p0.y() - k.py[j], dz = p0.z() - k.pz[j];
        const double d2 = dx * dx + dy * dy + dz * dz;
        if (!(d2 <= cutoff_sq_) || k.log_w[j] == kNegInf) continue;
        const T ex = p.x() - k.px[j], ey = p.y() - k.py[j], ez = p.z() - k.pz[j];
        const T a = (k.log_w[j] - m) - (ex * ex + ey * ey + ez * ez) * inv_two_sigma_sq_;
        const T d = q.x() * k.qx[j] + q.y() * k.qy[j] + q.z() * k.qz[j] + q.w() * k.qw[j];
        sum += exp(a + kappa_ * d) + exp(a - kappa_ * d);
      }
    }
    return log(sum) + (log_normaliser_ + m);
  }
}

template <typename Derived>
typename Derived::Scalar VectorDensity::log_pdf(const Eigen::MatrixBase<Derived>& x) const {
  using T = typename Derived::Scalar;
  using std::exp;
  using std::log;
  if (x.cols() != 1 || x.rows() != dimension_) detail::throw_dimension_mismatch(x.rows() * x.cols(), dimension_);
  const double inv_two_sigma_sq = 0.5 / (sigma_ * sigma_);
  const int kernels = static_cast<int>(centres_.cols());
  // Pass 1, on values: the log-sum-exp shift.
  double m = -std::numeric_limits<double>::infinity();
  for (int j = 0; j < kernels; ++j) {
    double d2 = 0.0;
    for (int i = 0; i < dimension_; ++i) {
      const double e = scalar_value(x(i, 0)) - centres_(i, j);
      d2 += e * e;
    }
    const double t = log_weights_[j] - d2 * inv_two_sigma_sq;
    if (std::isnan(t)) return T(std::numeric_limits<double>::quiet_NaN());
    if (t > m) m = t;
  }
  if (m == -std::numeric_limits<double>::infinity()) return T(m);
  // Pass 2, in T (Eq. 17).
  T sum(0.0);
  for (int j = 0; j < kernels; ++j) {
    if (log_weights_[j] == -std::numeric_limits<double>::infinity()) continue;
    T d2(0.0);
    for (int i = 0; i < dimension_; ++i) {
      const T e = x(i, 0) - centres_(i, j);
      d2 += e * e;
    }
    sum += exp((log_weights_[j] - m) - d2 * inv_two_sigma_sq);
  }
  return log(sum) + (log_normaliser_ + m);
}

}  // namespace basin::density
