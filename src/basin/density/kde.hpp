// basin/density/kde.hpp — weighted kernel sets (Eq. 2) over the spaces basin needs.
//
//   pdf(x) = Σ_j w_j K(x | x_j, σ),   Σ_j w_j = 1                                  (Eq. 2)
//
// * FeatureDensity — R^3 × SO(3) × R^2: object models (Eq. 12) and contact models
//   (Eq. 16), with the marginal over r (Eq. 8) and sampling of (p, q) given r (Eq. 10).
// * PoseDensity    — R^3 × SO(3): query densities (Eq. 18).
// * VectorDensity  — R^D: the hand-configuration model (Eq. 17).
//
// All evaluation is in the log domain (log-sum-exp over kernels). Weights given to a
// constructor need not sum to one: they are normalised; negative, NaN or all-zero weights
// and wrong sizes throw std::invalid_argument naming the value.
//
// Truncation. With `Truncation::cutoff_sigmas = n > 0`, kernels whose centre is farther
// than n·σ_p from the query position (n·σ for VectorDensity) are skipped. Each skipped
// kernel's position factor is at most exp(−n²/2) of its peak (n = 5: 3.7e-6), so the
// relative error of the density is at most exp(−n²/2) wherever the nearest kernel is
// within n σ; farther away the truncated density is exactly zero (log −∞). n = 0 turns
// truncation off. Truncated evaluation uses a uniform grid over kernel positions with a
// cell of n σ_p, built once on construction.
//
// Thread safety: evaluation and sampling are const and may run concurrently (each caller
// brings its own Rng).
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "basin/core/pose.hpp"
#include "basin/core/rng.hpp"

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

/// Kernel set over R^3 × SO(3) × R^2.
class FeatureDensity {
 public:
  FeatureDensity(std::vector<Feature> kernels, std::vector<double> weights, Bandwidth bandwidth,
                 Truncation truncation = {});
  /// Equal weights 1/K (Eq. 12).
  FeatureDensity(std::vector<Feature> kernels, Bandwidth bandwidth, Truncation truncation = {});
  ~FeatureDensity();
  FeatureDensity(FeatureDensity&&) noexcept;
  FeatureDensity& operator=(FeatureDensity&&) noexcept;

  std::size_t size() const { return kernels_.size(); }
  const std::vector<Feature>& kernels() const { return kernels_; }
  const std::vector<double>& weights() const { return weights_; }  ///< normalised
  const Bandwidth& bandwidth() const { return bandwidth_; }

  /// log pdf(p, q, r) (Eq. 2 with the kernel of Eq. 4).
  double log_pdf(const Feature& x) const;
  /// log pdf(r), the marginal over pose (Eq. 8).
  double log_marginal_descriptor(const Eigen::Vector2d& r) const;
  /// Normalised weights of the conditional pdf(p, q | r) (Eq. 10): w_j N2(r|r_j) / Σ.
  std::vector<double> conditional_weights(const Eigen::Vector2d& r) const;
  /// A sample x ~ pdf: a kernel by weight, then its Gaussian position, Θ orientation and
  /// Gaussian descriptor.
  Feature sample(Rng& rng) const;
  /// A pose sample (p, q) ~ pdf(p, q | r) (Eq. 10).
  Pose sample_pose_given_descriptor(const Eigen::Vector2d& r, Rng& rng) const;

 private:
  std::vector<Feature> kernels_;
  std::vector<double> weights_;
  std::vector<double> log_weights_;
  Bandwidth bandwidth_;
  Truncation truncation_;
  std::unique_ptr<PositionGrid> grid_;
};

/// Kernel set over R^3 × SO(3) (query densities, Eq. 18).
class PoseDensity {
 public:
  PoseDensity(std::vector<Pose> kernels, std::vector<double> weights, double sigma_position,
              double kappa, Truncation truncation = {});
  ~PoseDensity();
  PoseDensity(PoseDensity&&) noexcept;
  PoseDensity& operator=(PoseDensity&&) noexcept;

  std::size_t size() const { return kernels_.size(); }
  const std::vector<Pose>& kernels() const { return kernels_; }
  const std::vector<double>& weights() const { return weights_; }

  double log_pdf(const Pose& s) const;
  Pose sample(Rng& rng) const;

 private:
  std::vector<Pose> kernels_;
  std::vector<double> weights_;
  std::vector<double> log_weights_;
  double sigma_position_;
  double kappa_;
  Truncation truncation_;
  std::unique_ptr<PositionGrid> grid_;
};

/// Kernel set over R^D with an isotropic Gaussian kernel (Eq. 17).
class VectorDensity {
 public:
  VectorDensity(std::vector<Eigen::VectorXd> kernels, std::vector<double> weights, double sigma);

  std::size_t size() const { return kernels_.size(); }
  int dimension() const { return dimension_; }
  const std::vector<Eigen::VectorXd>& kernels() const { return kernels_; }
  const std::vector<double>& weights() const { return weights_; }
  double sigma() const { return sigma_; }

  double log_pdf(const Eigen::VectorXd& x) const;
  Eigen::VectorXd sample(Rng& rng) const;

 private:
  std::vector<Eigen::VectorXd> kernels_;
  std::vector<double> weights_;
  std::vector<double> log_weights_;
  double sigma_;
  int dimension_ = 0;
};

/// Index j with probability w_j (w normalised); used by every sampler.
std::size_t sample_index(const std::vector<double>& weights, Rng& rng);

}  // namespace basin::density
