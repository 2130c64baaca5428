// basin/infer/query_density.hpp — query densities Q_i (paper Sec. VI.A, Alg. 1, Eq. 18).
//
// A query density is, for one hand link and one object model, a density over the pose of
// that link in the object's (world) frame: where the link may be placed at the equilibrium
// so that the surface under it looks like the surface under it in the training example.
// It is estimated by Monte Carlo (Alg. 1), K_Q samples j = 1..K_Q:
//
//   (v̂_j, r̂_j) ~ O(v, r)               a surface feature of the object model (Eq. 12)
//   û_j        ~ M_i(u | r̂_j)          the link relative to that feature (Eq. 10)
//   w_j        = M_i(r̂_j)              the contact model's curvature marginal (Eq. 8)
//   ŝ_j        = v̂_j ∘ û_j             world_T_link = world_T_feature · feature_T_link
//
//   Q_i(s) ≃ Σ_j w_j N3(p | p̂_j, σ_p) Θ(q | q̂_j, κ),   Σ_j w_j = 1                  (Eq. 18)
//
// with σ_p and κ those of the contact model M_i (its bandwidth). The weights are computed
// in the log domain and normalised by their maximum before exponentiation, so a sample set
// whose curvatures all lie far from the model's gets finite, normalised weights. Then the
// lightest samples that together carry at most δ of the total weight are dropped (δ =
// negligible_mass, by default e^{−n²/2} = 3.7e-6 for the n = 5 cut-off) and the rest
// renormalised: the density changes by at most δ·sup K in absolute terms — the cut-off's
// own bound — and by a factor ≤ 1/(1 − δ) upwards. Alg. 1's weights M_i(r̂) span many
// orders of magnitude (samples on surface patches whose curvature the model never saw),
// so this drops about a third of the 10 000 kernels on the shipped models (measured on
// the catalogue mug and stock pot: 32 % and 35 %): the likelihood's evaluations got about
// 20 % faster (bench_infer).
//
// Conditional sampling and the marginal share one pass over M_i's kernels (a kernel k has
// a_k = log w_k − |r̂ − r_k|²/2σ_r²): the marginal is log N2-normaliser + log Σ_k e^{a_k}
// and û is drawn from kernel k with probability e^{a_k}/Σ, then its Gaussian position and
// Θ orientation. Terms with a_k below max − 40 are not exponentiated (each is < 4.3e-18 of
// the largest: the sum's relative error is ≤ K_M · 4.3e-18, the selection probabilities'
// absolute error likewise). This is the same draw as FeatureDensity::log_marginal_descriptor
// followed by sample_pose_given_descriptor (tested against both), in one pass instead of
// two, without exponentiating far kernels, and with the density module's vector exponential
// (density/kde_eval.hpp; docs/performance.md has the timings).
//
// Evaluation. Q is evaluated truncated: kernels beyond n σ_p of the query are skipped
// (n = cutoff_sigmas = 5 by default; density/kde.hpp: 0 ≤ Q − Q_n ≤ e^{−n²/2} sup K).
// (An orientation partition of the kernels was tried to skip kernels turned far from the
// query, and dropped: the kernels of one link on one object cover SO(3) broadly — principal
// directions are unsigned and contact models are half-turn symmetrised — so 16 cells had
// radii of 60–80° and saved nothing (measured on the mug with models learned from a small
// demonstration set).
// Far from every kernel the truncated value is exactly zero (log −∞), which would make a
// product of 10–16 links' densities infinite almost everywhere. The fallback: where the
// truncated log Q is −∞, log Q is evaluated EXACTLY over a fixed subsample of the kernels —
// `fallback_kernels` (default 256) drawn by systematic resampling by weight (deterministic:
// offset ½, no random draw), with equal weights — an unbiased estimate of Q from the kernels
// that dominate it. Properties:
//   * finite for every finite query (the exact sum's log-sum-exp shift never underflows);
//   * where it applies, every kernel is beyond the cut-off, so Q ≤ e^{−n²/2} sup K and
//     the fallback's absolute error is of that order as well; its relative error is
//     unbounded (it sees 256 of K_Q kernels; far away the nearest kernel dominates and may
//     not be among them);
//   * it is discontinuous where the truncated support ends: there the value jumps from the
//     truncated sum (a few kernels' tails, each ≤ e^{−n²/2} sup K) to the subsample's
//     value. Both sides are at least n²/2 = 12.5 nats below a kernel's peak, so the jump
//     sits in a region no optimum lives in; it gives optimisers a slope towards the kernels
//     instead of a flat +∞.
// The templated path (double, ceres::Jet) makes every choice (kernels, fallback) on
// the value and differentiates the smooth sum over what it kept.
//
// Threads: a QueryDensity is immutable and may be evaluated and sampled concurrently.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "basin/cloud/object_model.hpp"
#include "basin/core/pose.hpp"
#include "basin/core/rng.hpp"
#include "basin/density/kde.hpp"
#include "basin/learn/contact_model.hpp"
#include "basin/learn/grasp_model.hpp"

namespace basin::infer {

struct QueryOptions {
  int kernels = 10000;            ///< K_Q, samples drawn per query density (DESIGN.md)
  double cutoff_sigmas = 5.0;     ///< truncation of evaluation, in σ_p (> 0)
  int fallback_kernels = 256;     ///< exact subsample used beyond the truncated support (≥ 1)
  /// δ: the lightest kernels carrying together at most this fraction of the weight are
  /// dropped; < 0: e^{−n²/2} with n = cutoff_sigmas; 0: keep every kernel.
  double negligible_mass = -1.0;
  int threads = 2;                ///< query densities built in parallel (results do not depend on it)
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// One query density Q_i (Eq. 18) with the truncation and far-field fallback described above.
class QueryDensity {
 public:
  /// `kernels`/`weights` as for density::PoseDensity (weights need not be normalised).
  QueryDensity(std::vector<Pose> kernels, std::vector<double> weights, double sigma_position, double kappa,
               int link, std::string link_name, const QueryOptions& options = {});

  int link() const { return link_; }  ///< index into HandModel::links()
  const std::string& link_name() const { return link_name_; }
  /// The truncated Q (kernels, weights, sampling).
  const density::PoseDensity& density() const { return density_; }
  /// The exact subsample used where the truncated Q is zero.
  const density::PoseDensity& fallback() const { return fallback_; }
  std::size_t size() const { return density_.size(); }
  /// Kish's effective sample size (Σ w)² / Σ w² of the weights, a diagnostic of Alg. 1.
  double effective_sample_size() const { return effective_sample_size_; }
  /// n of the cut-offs (the options' cutoff_sigmas).
  double cutoff_sigmas() const { return cutoff_sigmas_; }
  /// log of the mean of Alg. 1's weights BEFORE their normalisation, log (1/K_Q) Σ_j M_i(r̂_j):
  /// how well the object's surface curvatures match the contact model's (a Monte Carlo
  /// estimate of E_O[M_i(r)]). Eq. 18 normalises this away (the paper does too); it is kept
  /// as a diagnostic and for InferOptions::surface_match_weight. NaN when not made by Alg. 1.
  double log_mass() const { return log_mass_; }
  void set_log_mass(double log_mass) { log_mass_ = log_mass; }

  /// log Q(world_T_link), truncated, with the fallback (finite for finite queries; NaN for NaN).
  double log_pdf(const Pose& world_T_link) const { return log_pdf(world_T_link.position, world_T_link.rotation); }
  /// out[i] = queries[i].log_pdf(*poses[i]) for every density of `queries`, the same values,
  /// with every density's kernels requested from memory first (PoseDensity::log_pdf_each).
  static void log_pdf_each(const std::vector<QueryDensity>& queries, const Pose* const* poses, double* out);
  /// The same for log_pdf_gradient: out[i] and gradients[i] for every density of `queries`.
  static void log_pdf_gradient_each(const std::vector<QueryDensity>& queries, const Pose* const* poses, double* out,
                                    Eigen::Matrix<double, 7, 1>* gradients);
  /// The same for any scalar T (double, ceres::Jet): see PoseDensity::log_pdf<T>.
  template <typename T>
  T log_pdf(const Eigen::Matrix<T, 3, 1>& p, const Eigen::Quaternion<T>& q) const;
  /// log Q and its gradient with respect to (p_x, p_y, p_z, q_x, q_y, q_z, q_w) (q in R^4,
  /// as given), in the density module's vector code (PoseDensity::log_pdf_and_gradient),
  /// with the fallback; 0 where not finite.
  double log_pdf_gradient(const Eigen::Vector3d& p, const Eigen::Quaterniond& q,
                          Eigen::Matrix<double, 7, 1>& gradient) const;
  /// The same by automatic differentiation of the templated path (ceres::Jet<7>): the
  /// oracle of tests and benchmarks.
  double log_pdf_gradient_reference(const Eigen::Vector3d& p, const Eigen::Quaterniond& q,
                                    Eigen::Matrix<double, 7, 1>& gradient) const;

 private:
  density::PoseDensity density_;
  density::PoseDensity fallback_;
  double cutoff_sigmas_ = 5.0;
  int link_ = -1;
  std::string link_name_;
  double effective_sample_size_ = 0.0;
  double log_mass_ = std::numeric_limits<double>::quiet_NaN();
};

/// Alg. 1: the query density of contact model `contact` on object model `object`,
/// K_Q = options.kernels samples drawn from `rng`. Deterministic given the rng's state.
/// Throws std::invalid_argument for bad options.
QueryDensity make_query_density(const learn::ContactModel& contact, const cloud::ObjectModel& object,
                                const QueryOptions& options, Rng& rng);

/// The query densities of every contact model of every example of every type:
/// result[type][example][k] for models.types[type].examples[example].contact_models[k].
/// Density (t, e, k) draws from Rng(seed).split(t).split(e).split(k), so the result depends
/// neither on the loop order nor on options.threads (work is spread over that many threads).
using QueryDensitySet = std::vector<std::vector<std::vector<QueryDensity>>>;
QueryDensitySet make_query_densities(const learn::GraspModels& models, const cloud::ObjectModel& object,
                                     const QueryOptions& options, std::uint64_t seed);

/// A contact model's descriptor marginal and conditional draw in one pass (see the header
/// comment), with the kernels' log weights and descriptors laid out once. Holds scratch:
/// use one instance per thread. Refers to `contact`, which must outlive it.
class DescriptorConditional {
 public:
  explicit DescriptorConditional(const density::FeatureDensity& contact);
  /// Returns log M_i(r) (Eq. 8) and draws û ~ M_i(u | r) (Eq. 10) into *u, using the same
  /// draws from `rng` as FeatureDensity::sample_pose_given_descriptor. r must be finite.
  double sample(const Eigen::Vector2d& r, Rng& rng, Pose* u) const;

 private:
  const density::FeatureDensity& contact_;
  std::vector<double> log_w_, r0_, r1_;
  double inv_two_sigma_r_sq_ = 0.0;
  double log_normaliser_ = 0.0;
  mutable std::vector<double> scratch_;
};

/// One sample of Alg. 1's inner loop: (v̂, r̂) ~ O, û ~ M_i(u | r̂); returns ŝ = v̂ ∘ û
/// (world_T_link) and sets *log_weight = log M_i(r̂).
Pose sample_query_kernel(const DescriptorConditional& contact, const cloud::ObjectModel& object, Rng& rng,
                         double* log_weight);

// --- template bodies ---------------------------------------------------------------------

template <typename T>
T QueryDensity::log_pdf(const Eigen::Matrix<T, 3, 1>& p, const Eigen::Quaternion<T>& q) const {
  const T v = density_.log_pdf(p, q);
  if (scalar_value(v) == -std::numeric_limits<double>::infinity()) return fallback_.log_pdf(p, q);
  return v;
}

}  // namespace basin::infer
