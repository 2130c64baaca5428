#include "basin/infer/query_density.hpp"

#include "basin/core/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>

#include <ceres/jet.h>

#include "basin/density/kde_eval.hpp"
#include "basin/density/kernels.hpp"

namespace basin::infer {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();
// Terms this far (in nats) below the largest are not exponentiated (header comment).
constexpr double kNegligible = 40.0;

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument("QueryOptions: " + what); }

/// `count` kernels drawn by systematic resampling by weight (offset ½), for the fallback.
std::vector<Pose> systematic_subsample(const std::vector<Pose>& kernels, const std::vector<double>& weights,
                                       std::size_t count) {
  std::vector<Pose> out;
  out.reserve(count);
  double total = 0.0;
  for (double w : weights) total += w;
  double running = 0.0;
  std::size_t j = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const double u = (static_cast<double>(i) + 0.5) / static_cast<double>(count) * total;
    while (j + 1 < kernels.size() && running + weights[j] <= u) running += weights[j++];
    while (weights[j] == 0.0 && j + 1 < kernels.size()) ++j;  // never pick a zero-weight kernel
    out.push_back(kernels[j]);
  }
  return out;
}

}  // namespace

void QueryOptions::validate() const {
  if (kernels < 1) bad("kernels (K_Q) must be >= 1, got " + std::to_string(kernels));
  if (!(cutoff_sigmas > 0) || !std::isfinite(cutoff_sigmas))
    bad("cutoff_sigmas must be finite and > 0, got " + std::to_string(cutoff_sigmas));
  if (fallback_kernels < 1) bad("fallback_kernels must be >= 1, got " + std::to_string(fallback_kernels));
  if (threads < 1) bad("threads must be >= 1, got " + std::to_string(threads));
  if (!(negligible_mass < 1) || std::isnan(negligible_mass))
    bad("negligible_mass must be < 1 (negative: e^{-n^2/2}), got " + std::to_string(negligible_mass));
}

// --- QueryDensity ------------------------------------------------------------------------

QueryDensity::QueryDensity(std::vector<Pose> kernels, std::vector<double> weights, double sigma_position, double kappa,
                           int link, std::string link_name, const QueryOptions& options)
    : density_(kernels, weights, sigma_position, kappa, density::Truncation{options.cutoff_sigmas}),
      fallback_(kernels.size() <= static_cast<std::size_t>(options.fallback_kernels)
                    ? density::PoseDensity(kernels, weights, sigma_position, kappa, density::Truncation{0.0})
                    : density::PoseDensity(systematic_subsample(kernels, density_.weights(),
                                                                static_cast<std::size_t>(options.fallback_kernels)),
                                           std::vector<double>(static_cast<std::size_t>(options.fallback_kernels), 1.0),
                                           sigma_position, kappa, density::Truncation{0.0})),
      cutoff_sigmas_(options.cutoff_sigmas),
      link_(link),
      link_name_(std::move(link_name)) {
  options.validate();
  double sum_sq = 0.0;
  for (double x : density_.weights()) sum_sq += x * x;  // normalised: Σ w = 1
  effective_sample_size_ = sum_sq > 0 ? 1.0 / sum_sq : 0.0;
}

void QueryDensity::log_pdf_each(const std::vector<QueryDensity>& queries, const Pose* const* poses, double* out) {
  thread_local std::vector<const density::PoseDensity*> truncated;
  truncated.resize(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) truncated[i] = &queries[i].density_;
  density::PoseDensity::log_pdf_each(truncated.data(), poses, queries.size(), out);
  for (std::size_t i = 0; i < queries.size(); ++i)
    if (out[i] == -std::numeric_limits<double>::infinity()) out[i] = queries[i].fallback_.log_pdf(*poses[i]);
}

void QueryDensity::log_pdf_gradient_each(const std::vector<QueryDensity>& queries, const Pose* const* poses,
                                         double* out, Eigen::Matrix<double, 7, 1>* gradients) {
  thread_local std::vector<const density::PoseDensity*> truncated;
  truncated.resize(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) truncated[i] = &queries[i].density_;
  density::PoseDensity::log_pdf_and_gradient_each(truncated.data(), poses, queries.size(), out, gradients);
  for (std::size_t i = 0; i < queries.size(); ++i) {
    if (out[i] == -std::numeric_limits<double>::infinity())
      out[i] = queries[i].fallback_.log_pdf_and_gradient(poses[i]->position, poses[i]->rotation, gradients[i]);
    if (!std::isfinite(out[i]) || !gradients[i].allFinite()) gradients[i].setZero();
  }
}

double QueryDensity::log_pdf_gradient(const Eigen::Vector3d& p, const Eigen::Quaterniond& q,
                                      Eigen::Matrix<double, 7, 1>& gradient) const {
  double v = density_.log_pdf_and_gradient(p, q, gradient);
  if (v == -std::numeric_limits<double>::infinity()) v = fallback_.log_pdf_and_gradient(p, q, gradient);
  if (!std::isfinite(v) || !gradient.allFinite()) gradient.setZero();
  return v;
}

double QueryDensity::log_pdf_gradient_reference(const Eigen::Vector3d& p, const Eigen::Quaterniond& q,
                                                Eigen::Matrix<double, 7, 1>& gradient) const {
  using J = ceres::Jet<double, 7>;
  const Eigen::Matrix<J, 3, 1> pj(J(p.x(), 0), J(p.y(), 1), J(p.z(), 2));
  const Eigen::Quaternion<J> qj(J(q.w(), 6), J(q.x(), 3), J(q.y(), 4), J(q.z(), 5));
  const J v = log_pdf(pj, qj);
  if (!std::isfinite(v.a) || !v.v.allFinite()) {
    gradient.setZero();
    return v.a;
  }
  gradient = v.v;
  return v.a;
}

// --- Alg. 1 ---------------------------------------------------------------------------------

DescriptorConditional::DescriptorConditional(const density::FeatureDensity& contact) : contact_(contact) {
  const auto& kernels = contact.kernels();
  const auto& weights = contact.weights();
  log_w_.resize(kernels.size());
  r0_.resize(kernels.size());
  r1_.resize(kernels.size());
  for (std::size_t k = 0; k < kernels.size(); ++k) {
    log_w_[k] = weights[k] > 0 ? std::log(weights[k]) : kNegInf;
    r0_[k] = kernels[k].r.x();
    r1_[k] = kernels[k].r.y();
  }
  const double sigma_r = contact.bandwidth().descriptor;
  inv_two_sigma_r_sq_ = 0.5 / (sigma_r * sigma_r);
  log_normaliser_ = density::log_gaussian_normaliser(2, sigma_r);
  scratch_.resize(kernels.size());
}

double DescriptorConditional::sample(const Eigen::Vector2d& r, Rng& rng, Pose* u) const {
  if (!r.allFinite()) throw std::invalid_argument("DescriptorConditional::sample: descriptor must be finite");
  const std::size_t n = log_w_.size();
  double* a = scratch_.data();
  // a_k = log w_k − |r − r_k|² / 2σ_r², their maximum m, then running sums of e^{a_k − m}
  // with negligible terms skipped (Eq. 8, 10), in the density module's vector code.
  double m = kNegInf;
  const double sum = density::detail::descriptor_running_sums(log_w_.data(), r0_.data(), r1_.data(), n, r.x(), r.y(),
                                                              inv_two_sigma_r_sq_, kNegligible, a, &m);
  // The kernel: the first whose running sum exceeds u·Σ (as FeatureDensity's pick).
  const double target = rng.uniform() * sum;
  std::size_t j = static_cast<std::size_t>(std::upper_bound(a, a + n, target) - a);
  if (j >= n) {
    j = n - 1;
    while (j > 0 && a[j] == a[j - 1]) --j;
  }
  const Pose& c = contact_.kernels()[j].pose;
  const density::Bandwidth& bw = contact_.bandwidth();
  u->position = c.position + bw.position * rng.normal_vector<3>();
  u->rotation = density::sample_theta(c.rotation, bw.kappa, rng);
  return m + std::log(sum) + log_normaliser_;  // Eq. 8
}

Pose sample_query_kernel(const DescriptorConditional& contact, const cloud::ObjectModel& object, Rng& rng,
                         double* log_weight) {
  const density::Feature x = object.density.sample(rng);  // (v̂, r̂) ~ O
  Pose feature_T_link;
  *log_weight = contact.sample(x.r, rng, &feature_T_link);  // û ~ M_i(u | r̂), w = M_i(r̂)
  return (x.pose * feature_T_link).normalized();            // ŝ = v̂ ∘ û
}

QueryDensity make_query_density(const learn::ContactModel& contact, const cloud::ObjectModel& object,
                                const QueryOptions& options, Rng& rng) {
  options.validate();
  const std::size_t k_q = static_cast<std::size_t>(options.kernels);
  const DescriptorConditional conditional(contact.density);
  std::vector<Pose> kernels(k_q);
  std::vector<double> log_w(k_q);
  double max_log_w = kNegInf;
  for (std::size_t j = 0; j < k_q; ++j) {
    kernels[j] = sample_query_kernel(conditional, object, rng, &log_w[j]);
    max_log_w = std::max(max_log_w, log_w[j]);
  }
  // Normalise in the log domain, then drop the lightest kernels carrying together at most δ
  // of the weight (header comment); the others keep their order.
  std::vector<double> w(k_q);
  double total = 0.0;
  for (std::size_t j = 0; j < k_q; ++j) total += (w[j] = std::exp(log_w[j] - max_log_w));
  const double delta = options.negligible_mass < 0 ? std::exp(-0.5 * options.cutoff_sigmas * options.cutoff_sigmas)
                                                   : options.negligible_mass;
  std::vector<char> drop(k_q, 0);
  {
    std::vector<std::size_t> order(k_q);
    for (std::size_t j = 0; j < k_q; ++j) order[j] = j;
    std::stable_sort(order.begin(), order.end(), [&w](std::size_t a, std::size_t b) { return w[a] < w[b]; });
    double dropped = 0.0;
    for (std::size_t i = 0; i + 1 < k_q; ++i) {  // never drop the heaviest
      const std::size_t j = order[i];
      if (w[j] > 0.0 && dropped + w[j] > delta * total) break;
      dropped += w[j];
      drop[j] = 1;
    }
  }
  std::vector<Pose> kept;
  std::vector<double> weights;
  kept.reserve(k_q);
  weights.reserve(k_q);
  for (std::size_t j = 0; j < k_q; ++j) {
    if (drop[j]) continue;
    kept.push_back(kernels[j]);
    weights.push_back(w[j]);
  }
  const density::Bandwidth& bw = contact.density.bandwidth();
  QueryDensity q(std::move(kept), std::move(weights), bw.position, bw.kappa, contact.link, contact.link_name, options);
  // Alg. 1's weights before normalisation: log of their mean, (1/K_Q) Σ_j M_i(r̂_j).
  q.set_log_mass(max_log_w + std::log(total) - std::log(static_cast<double>(k_q)));
  return q;
}

QueryDensitySet make_query_densities(const learn::GraspModels& models, const cloud::ObjectModel& object,
                                     const QueryOptions& options, std::uint64_t seed) {
  options.validate();
  struct Job {
    std::size_t t, e, k;
  };
  std::vector<Job> jobs;
  for (std::size_t t = 0; t < models.types.size(); ++t)
    for (std::size_t e = 0; e < models.types[t].examples.size(); ++e)
      for (std::size_t k = 0; k < models.types[t].examples[e].contact_models.size(); ++k) jobs.push_back({t, e, k});
  std::vector<std::optional<QueryDensity>> results(jobs.size());
  const Rng root(seed);
  parallel_for(jobs.size(), static_cast<std::size_t>(options.threads), [&](std::size_t i) {
    const Job& job = jobs[i];
    Rng rng = root.split(job.t).split(job.e).split(job.k);
    results[i].emplace(make_query_density(models.types[job.t].examples[job.e].contact_models[job.k], object, options, rng));
  });

  QueryDensitySet out(models.types.size());
  for (std::size_t t = 0; t < models.types.size(); ++t) out[t].resize(models.types[t].examples.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) out[jobs[i].t][jobs[i].e].push_back(std::move(*results[i]));
  return out;
}

}  // namespace basin::infer
