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
// Sampling. The K_Q draws of one density come from a density::FastRng (xoshiro256++)
// seeded by one number of the caller's Rng, through the density module's exact samplers
// (density/samplers.hpp: the ziggurat for normals, Wood's vMF step with Beta(3/2, 3/2) from
// a point in the disc, Marsaglia's direction on S²); the object's features by
// density::FeatureSampler (made once per object). Rng's own streams, which demonstrations,
// learning, the annealing and the trials use, are not touched.
//
// The conditional and the marginal (DescriptorConditional). For a kernel k of M_i let
// a_k = log w_k − |r̂ − r_k|²/2σ_r², m = max_k a_k. Then M_i(r̂) = N2-normaliser · e^m Σ_k
// e^{a_k − m} (Eq. 8), and û is drawn from kernel k with probability e^{a_k − m}/Σ (Eq. 10),
// then its Gaussian position and Θ orientation. Terms with a_k ≤ m − 40 (kNegligible) are
// counted 0 (each is < 4.3e-18 of the largest: the sum's relative error is ≤ K_M · 4.3e-18,
// the selection probabilities' absolute error likewise). The kernels are laid out cell by
// cell of a grid over their descriptors (cells of side ≥ 2σ_r, each padded to a multiple
// of 4 with weight-0 kernels), and a draw evaluates only the cells that can hold a kept
// term:
//   * every kernel k of cell c has a_k ≤ U_c = max_{k∈c} log w_k − dist(r̂, box_c)²/2σ_r²
//     (box_c the bounding box of the cell's descriptors);
//   * m ≥ m_low, the largest a_k over the cells' first kernels;
//   * so a cell with U_c < m_low − 40 holds only terms ≤ m − 40, which the full scan counts
//     0 (a margin of 1e-9 (1 + |m_low|) nats covers the rounding of a_k and U_c), and the
//     kernel attaining m lies in a kept cell.
// The kept cells' terms are then the full scan's non-zero terms, in the same order and in
// the same lanes of the same blocks of four (cells are padded to whole blocks): the same
// m, the same sums, bit for bit, and so the same kernel for the same uniform
// (DescriptorConditional::select_full_scan is that full scan, tested against it on random,
// far and empty-neighbourhood descriptors, and against FeatureDensity's marginal and
// conditional weights). The sums are in this file's vector code (an AVX2 build and a
// baseline build of the same source, without FMA: the same bits); the kernel is found by
// a binary search over the blocks' running sums, then in its block.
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
#include "basin/density/samplers.hpp"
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
};

/// Alg. 1: the query density of contact model `contact` on object model `object`,
/// K_Q = options.kernels samples drawn from a density::FastRng seeded by one number of `rng`
/// (header comment). Deterministic given the rng's state.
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

/// A contact model's descriptor marginal and conditional draw (see the header comment):
/// the kernels' log weights and descriptors laid out once, cell by cell of a grid over the
/// descriptors, so that a draw evaluates only the cells that can hold a non-negligible term.
/// Holds scratch: use one instance per thread. Refers to `contact`, which must outlive it.
class DescriptorConditional {
 public:
  explicit DescriptorConditional(const density::FeatureDensity& contact);
  /// Returns log M_i(r) (Eq. 8) and draws û ~ M_i(u | r) (Eq. 10) into *u: the kernel by
  /// select() from one uniform, then its Gaussian position and Θ orientation by the density
  /// module's samplers (density/samplers.hpp). r must be finite, else std::invalid_argument.
  double sample(const Eigen::Vector2d& r, density::FastRng& rng, Pose* u) const;
  /// The kernel of Eq. 10 for the uniform `uniform` in [0, 1): the first, in order(), whose
  /// running conditional weight exceeds uniform · Σ; *kernel is its index in contact.kernels().
  /// Returns log M_i(r). Evaluates only the cells that can hold a term within kNegligible
  /// nats of the largest (header comment); *evaluated (if given) is how many kernel slots it
  /// evaluated. The same kernel and the same value, bit for bit, as select_full_scan.
  double select(const Eigen::Vector2d& r, double uniform, std::size_t* kernel, std::size_t* evaluated = nullptr) const;
  /// The same over every kernel: the oracle of tests and benchmarks.
  double select_full_scan(const Eigen::Vector2d& r, double uniform, std::size_t* kernel) const;
  /// The order of the running sums: order()[i] is the index in contact.kernels() of the
  /// i-th kernel summed.
  const std::vector<std::uint32_t>& order() const { return order_; }
  std::size_t cells() const { return cells_.size(); }
  std::size_t slots() const { return log_w_.size(); }  ///< kernels with the cells' padding

 private:
  static constexpr std::uint32_t kPadding = 0xFFFFFFFFu;
  struct Cell {
    std::uint32_t begin, end;   // range in the arrays below, a multiple of 4 long
    double lo0, hi0, lo1, hi1;  // bounding box of the cell's descriptors
    double max_log_w;           // its largest log weight
  };
  double choose(std::size_t range_count, const Eigen::Vector2d& r, double uniform, std::size_t* kernel) const;

  const density::FeatureDensity& contact_;
  density::ThetaSampler theta_;
  std::vector<double> log_w_, r0_, r1_;  // cell by cell, each cell padded to a multiple of 4
  std::vector<std::uint32_t> index_;     // → contact.kernels() (kPadding for the padding)
  std::vector<std::uint32_t> order_;     // index_ without the padding
  std::vector<Cell> cells_;
  double inv_two_sigma_r_sq_ = 0.0;
  double log_normaliser_ = 0.0;
  mutable std::vector<double> terms_, blocks_, bound_;
  mutable std::vector<std::uint32_t> ranges_;
};

/// The object model's features drawn as Alg. 1 needs them (density::FeatureSampler), made
/// once per object and shared by every query density of it.
using ObjectSampler = density::FeatureSampler;

/// One sample of Alg. 1's inner loop: (v̂, r̂) ~ O, û ~ M_i(u | r̂); returns ŝ = v̂ ∘ û
/// (world_T_link) and sets *log_weight = log M_i(r̂).
Pose sample_query_kernel(const DescriptorConditional& contact, const ObjectSampler& object, density::FastRng& rng,
                         double* log_weight);

/// make_query_density with the object's sampler made by the caller (make_query_densities
/// makes one for all densities).
QueryDensity make_query_density(const learn::ContactModel& contact, const ObjectSampler& object,
                                const QueryOptions& options, Rng& rng);

// --- template bodies ---------------------------------------------------------------------

template <typename T>
T QueryDensity::log_pdf(const Eigen::Matrix<T, 3, 1>& p, const Eigen::Quaternion<T>& q) const {
  const T v = density_.log_pdf(p, q);
  if (scalar_value(v) == -std::numeric_limits<double>::infinity()) return fallback_.log_pdf(p, q);
  return v;
}

}  // namespace basin::infer
