#include "basin/infer/query_density.hpp"

#include "basin/core/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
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

DescriptorConditional::DescriptorConditional(const density::FeatureDensity& contact)
    : contact_(contact), theta_(contact.bandwidth().kappa) {
  const auto& kernels = contact.kernels();
  const auto& weights = contact.weights();
  const std::size_t n = kernels.size();
  if (n == 0) throw std::invalid_argument("DescriptorConditional: the contact model has no kernels");
  const double sigma_r = contact.bandwidth().descriptor;
  inv_two_sigma_r_sq_ = 0.5 / (sigma_r * sigma_r);
  log_normaliser_ = density::log_gaussian_normaliser(2, sigma_r);
  // The grid: square cells of side h ≥ 2σ_r over the descriptors' bounding box, at most
  // about n/8 of them (so that the pass over the cells costs a fraction of the pass over
  // the kernels it saves) and at most 1024 a side.
  double lo0 = kernels[0].r.x(), hi0 = lo0, lo1 = kernels[0].r.y(), hi1 = lo1;
  for (const density::Feature& k : kernels) {
    lo0 = std::min(lo0, k.r.x());
    hi0 = std::max(hi0, k.r.x());
    lo1 = std::min(lo1, k.r.y());
    hi1 = std::max(hi1, k.r.y());
  }
  const double area = std::max(hi0 - lo0, 1e-300) * std::max(hi1 - lo1, 1e-300);
  double h = std::max(2.0 * sigma_r, std::sqrt(area * 8.0 / static_cast<double>(n)));
  h = std::max({h, (hi0 - lo0) / 1024.0, (hi1 - lo1) / 1024.0});
  const auto cell_of = [&](const Eigen::Vector2d& r) {
    const auto c0 = static_cast<std::uint64_t>(std::min(1023.0, std::floor((r.x() - lo0) / h)));
    const auto c1 = static_cast<std::uint64_t>(std::min(1023.0, std::floor((r.y() - lo1) / h)));
    return c0 * 1024 + c1;
  };
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(n);
  for (std::size_t k = 0; k < n; ++k) keyed[k] = {cell_of(kernels[k].r), static_cast<std::uint32_t>(k)};
  std::sort(keyed.begin(), keyed.end());  // by cell, then by index
  // Each cell's range padded to a multiple of 4 with kernels of weight 0 (log w = −∞, index
  // kPadding), which add exactly 0 to every sum.
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t k = keyed[i].second;
    if (i == 0 || keyed[i].first != keyed[i - 1].first) {
      const double r0 = kernels[k].r.x(), r1 = kernels[k].r.y();
      cells_.push_back({static_cast<std::uint32_t>(log_w_.size()), 0, r0, r0, r1, r1, kNegInf});
    }
    Cell& c = cells_.back();
    order_.push_back(k);
    index_.push_back(k);
    log_w_.push_back(weights[k] > 0 ? std::log(weights[k]) : kNegInf);
    r0_.push_back(kernels[k].r.x());
    r1_.push_back(kernels[k].r.y());
    c.lo0 = std::min(c.lo0, r0_.back());
    c.hi0 = std::max(c.hi0, r0_.back());
    c.lo1 = std::min(c.lo1, r1_.back());
    c.hi1 = std::max(c.hi1, r1_.back());
    c.max_log_w = std::max(c.max_log_w, log_w_.back());
    if (i + 1 == n || keyed[i + 1].first != keyed[i].first) {
      while (log_w_.size() % 4 != 0) {
        index_.push_back(kPadding);
        log_w_.push_back(kNegInf);
        r0_.push_back(0.0);
        r1_.push_back(0.0);
      }
      c.end = static_cast<std::uint32_t>(log_w_.size());
    }
  }
  terms_.resize(log_w_.size());
  blocks_.resize(log_w_.size());  // four lane sums per block of four
  ranges_.resize(2 * cells_.size());
  bound_.resize(cells_.size());
}

double DescriptorConditional::choose(std::size_t range_count, const Eigen::Vector2d& r, double uniform,
                                     std::size_t* kernel) const {
  const std::uint32_t* ranges = ranges_.data();
  double m = kNegInf;
  const double sum = density::detail::descriptor_terms(log_w_.data(), r0_.data(), r1_.data(), ranges, range_count, r.x(), r.y(),
                                       inv_two_sigma_r_sq_, kNegligible, terms_.data(), blocks_.data(), &m);
  if (!(sum > 0.0)) {  // every weight zero: not a density (the learner never makes one)
    *kernel = order_.front();
    return kNegInf;
  }
  // The kernel: the first whose running sum exceeds u·Σ, the running sum taken block by
  // block of four, then within the block.
  std::size_t blocks = 0;
  for (std::size_t c = 0; c < range_count; ++c) blocks += (ranges[2 * c + 1] - ranges[2 * c]) / 4;
  const double target = uniform * sum;
  const double* lanes = blocks_.data();
  const auto through = [lanes](std::size_t j) {  // the running sum through block j
    const double* l = lanes + 4 * j;
    return (l[0] + l[1]) + (l[2] + l[3]);
  };
  std::size_t lo = 0, hi = blocks;  // the first block whose running sum exceeds u·Σ
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (through(mid) > target) hi = mid; else lo = mid + 1;
  }
  std::size_t j = lo;
  if (j >= blocks) {  // u·Σ rounded up to Σ: the last block that adds weight
    j = blocks - 1;
    while (j > 0 && through(j) == through(j - 1)) --j;
  }
  const double* e = &terms_[4 * j];
  double running = j > 0 ? through(j - 1) : 0.0;
  int lane = -1;
  for (int l = 0; l < 4; ++l) {
    if (e[l] > 0.0) lane = l;  // the block's last weighted kernel, if the sums' rounding says none
    if (e[l] > 0.0 && (running += e[l]) > target) {
      lane = l;
      break;
    }
  }
  // Position 4j + lane of the terms → its place in the cell-ordered arrays.
  std::size_t position = 4 * j + static_cast<std::size_t>(lane);
  for (std::size_t c = 0;; ++c) {
    const std::size_t len = ranges[2 * c + 1] - ranges[2 * c];
    if (position < len) {
      *kernel = index_[ranges[2 * c] + position];
      break;
    }
    position -= len;
  }
  return m + std::log(sum) + log_normaliser_;  // Eq. 8
}

double DescriptorConditional::select_full_scan(const Eigen::Vector2d& r, double uniform, std::size_t* kernel) const {
  if (!r.allFinite()) throw std::invalid_argument("DescriptorConditional::select_full_scan: descriptor must be finite");
  ranges_[0] = 0;
  ranges_[1] = static_cast<std::uint32_t>(log_w_.size());
  return choose(1, r, uniform, kernel);
}

double DescriptorConditional::select(const Eigen::Vector2d& r, double uniform, std::size_t* kernel,
                                     std::size_t* evaluated) const {
  if (!r.allFinite()) throw std::invalid_argument("DescriptorConditional::select: descriptor must be finite");
  const double x = r.x(), y = r.y();
  // U_c = max_{k ∈ c} log w_k − dist(r, box_c)² / 2σ_r² ≥ a_k for every kernel k of cell c.
  // With them a lower bound on m = max_k a_k: the largest a_k of the cells' first kernels.
  double m_low = kNegInf;
  for (std::size_t c = 0; c < cells_.size(); ++c) {
    const Cell& cell = cells_[c];
    const double d0 = std::max(0.0, std::max(cell.lo0 - x, x - cell.hi0));
    const double d1 = std::max(0.0, std::max(cell.lo1 - y, y - cell.hi1));
    bound_[c] = cell.max_log_w - (d0 * d0 + d1 * d1) * inv_two_sigma_r_sq_;
    const double e0 = x - r0_[cell.begin], e1 = y - r1_[cell.begin];
    m_low = std::max(m_low, log_w_[cell.begin] - (e0 * e0 + e1 * e1) * inv_two_sigma_r_sq_);
  }
  // Cells whose bound is below m_low − kNegligible hold only terms the full scan counts 0;
  // the margin covers the rounding of a_k and of the bound.
  const double floor_value = m_low - kNegligible - 1e-9 * (1.0 + std::abs(m_low));
  std::size_t count = 0, n = 0;
  for (std::size_t c = 0; c < cells_.size(); ++c) {
    if (!(bound_[c] >= floor_value) && m_low != kNegInf) continue;
    if (count > 0 && ranges_[2 * count - 1] == cells_[c].begin) {
      ranges_[2 * count - 1] = cells_[c].end;  // adjacent: one range
    } else {
      ranges_[2 * count] = cells_[c].begin;
      ranges_[2 * count + 1] = cells_[c].end;
      ++count;
    }
    n += cells_[c].end - cells_[c].begin;
  }
  if (evaluated) *evaluated = n;
  return choose(count, r, uniform, kernel);
}

double DescriptorConditional::sample(const Eigen::Vector2d& r, density::FastRng& rng, Pose* u) const {
  if (!r.allFinite()) throw std::invalid_argument("DescriptorConditional::sample: descriptor must be finite");
  std::size_t j = 0;
  const double log_m = select(r, rng.uniform(), &j);
  const Pose& c = contact_.kernels()[j].pose;
  const double sigma = contact_.bandwidth().position;
  const double n0 = density::sample_standard_normal(rng), n1 = density::sample_standard_normal(rng),
               n2 = density::sample_standard_normal(rng);
  u->position = c.position + sigma * Eigen::Vector3d(n0, n1, n2);
  u->rotation = theta_.sample(c.rotation, rng);
  return log_m;
}

Pose sample_query_kernel(const DescriptorConditional& contact, const ObjectSampler& object, density::FastRng& rng,
                         double* log_weight) {
  const density::Feature x = object.sample(rng);  // (v̂, r̂) ~ O
  Pose feature_T_link;
  *log_weight = contact.sample(x.r, rng, &feature_T_link);  // û ~ M_i(u | r̂), w = M_i(r̂)
  return (x.pose * feature_T_link).normalized();            // ŝ = v̂ ∘ û
}

QueryDensity make_query_density(const learn::ContactModel& contact, const cloud::ObjectModel& object,
                                const QueryOptions& options, Rng& rng) {
  options.validate();
  const ObjectSampler sampler(object.density);
  return make_query_density(contact, sampler, options, rng);
}

QueryDensity make_query_density(const learn::ContactModel& contact, const ObjectSampler& object,
                                const QueryOptions& options, Rng& rng) {
  options.validate();
  const std::size_t k_q = static_cast<std::size_t>(options.kernels);
  const DescriptorConditional conditional(contact.density);
  density::FastRng fast(rng);  // the draws below: one number from rng
  std::vector<Pose> kernels(k_q);
  std::vector<double> log_w(k_q);
  double max_log_w = kNegInf;
  for (std::size_t j = 0; j < k_q; ++j) {
    kernels[j] = sample_query_kernel(conditional, object, fast, &log_w[j]);
    max_log_w = std::max(max_log_w, log_w[j]);
  }
  // Normalise in the log domain, then drop the lightest kernels carrying together at most δ
  // of the weight (header comment); the others keep their order. Only kernels of weight
  // ≤ δ·Σ can be dropped, so only those are sorted (lightest first, ties by index): the
  // same set as sorting all.
  std::vector<double> w(k_q);
  double total = 0.0;
  for (std::size_t j = 0; j < k_q; ++j) total += (w[j] = std::exp(log_w[j] - max_log_w));
  const double delta = options.negligible_mass < 0 ? std::exp(-0.5 * options.cutoff_sigmas * options.cutoff_sigmas)
                                                   : options.negligible_mass;
  std::vector<char> drop(k_q, 0);
  {
    std::vector<std::size_t> order;
    for (std::size_t j = 0; j < k_q; ++j)
      if (w[j] <= delta * total) order.push_back(j);
    std::stable_sort(order.begin(), order.end(), [&w](std::size_t a, std::size_t b) { return w[a] < w[b]; });
    double dropped = 0.0;
    const std::size_t last = std::min(order.size(), k_q - 1);  // never drop the heaviest
    for (std::size_t i = 0; i < last; ++i) {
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
  return QueryDensity(std::move(kept), std::move(weights), bw.position, bw.kappa, contact.link, contact.link_name, options);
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
  const ObjectSampler sampler(object.density);
  parallel_for(jobs.size(), static_cast<std::size_t>(options.threads), [&](std::size_t i) {
    const Job& job = jobs[i];
    Rng rng = root.split(job.t).split(job.e).split(job.k);
    results[i].emplace(make_query_density(models.types[job.t].examples[job.e].contact_models[job.k], sampler, options, rng));
  });

  QueryDensitySet out(models.types.size());
  for (std::size_t t = 0; t < models.types.size(); ++t) out[t].resize(models.types[t].examples.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) out[jobs[i].t][jobs[i].e].push_back(std::move(*results[i]));
  return out;
}

}  // namespace basin::infer
