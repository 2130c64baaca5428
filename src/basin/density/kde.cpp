#include "basin/density/kde.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>

#include "basin/core/log_math.hpp"
#include "basin/density/kde_eval.hpp"
#include "basin/density/kernels.hpp"

namespace basin::density {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kLog2 = 0.69314718055994530942;
// Grid cells are cut-off radius / kSubdivisions wide in y and z, and kRowSubdivisions times
// narrower along x (PositionGrid).
constexpr double kSubdivisions = 2.0;
constexpr double kRowSubdivisions = 4.0;

std::string number(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

[[noreturn]] void invalid(const std::string& where, const std::string& what) {
  throw std::invalid_argument(where + ": " + what);
}

void check_positive(const char* where, const char* name, double value) {
  if (!(value > 0.0) || !std::isfinite(value))
    invalid(where, std::string(name) + " must be positive and finite, got " + number(value));
}

void check_truncation(const char* where, const Truncation& t) {
  if (!(t.cutoff_sigmas >= 0.0) || !std::isfinite(t.cutoff_sigmas))
    invalid(where, "Truncation::cutoff_sigmas must be finite and >= 0 (0 = exact), got " + number(t.cutoff_sigmas));
}

/// Validated, normalised weights: finite, ≥ 0, not all zero, one per kernel.
std::vector<double> normalised_weights(const char* where, std::vector<double> w, std::size_t kernels) {
  if (kernels == 0) invalid(where, "the kernel set is empty");
  if (kernels > std::numeric_limits<std::uint32_t>::max() / 2)
    invalid(where, "too many kernels (" + std::to_string(kernels) + ")");
  if (w.size() != kernels)
    invalid(where, std::to_string(w.size()) + " weights for " + std::to_string(kernels) + " kernels");
  double max_w = 0.0;
  for (std::size_t j = 0; j < w.size(); ++j) {
    if (!(w[j] >= 0.0) || !std::isfinite(w[j]))
      invalid(where, "weight " + std::to_string(j) + " is " + number(w[j]) + " (weights must be finite and >= 0)");
    max_w = std::max(max_w, w[j]);
  }
  if (max_w == 0.0) invalid(where, "all weights are zero");
  double sum = 0.0;
  for (double& x : w) {
    x /= max_w;  // scale first so that the sum cannot overflow
    sum += x;
  }
  for (double& x : w) x /= sum;
  return w;
}

std::vector<double> logs_of(const std::vector<double>& w) {
  std::vector<double> out(w.size());
  for (std::size_t j = 0; j < w.size(); ++j) out[j] = w[j] > 0.0 ? std::log(w[j]) : -kInf;
  return out;
}

std::vector<double> cumulative_of(const std::vector<double>& w) {
  std::vector<double> c(w.size());
  std::partial_sum(w.begin(), w.end(), c.begin());
  return c;
}

/// Index by weight from running sums, one uniform draw; never a zero-weight index.
std::size_t pick(const std::vector<double>& cumulative, Rng& rng) {
  const double u = rng.uniform() * cumulative.back();
  std::size_t j = static_cast<std::size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin());
  if (j >= cumulative.size()) {  // u rounded up to the total: the last kernel with weight
    j = cumulative.size() - 1;
    while (j > 0 && cumulative[j] == cumulative[j - 1]) --j;
  }
  return j;
}

void check_position(const char* where, const Eigen::Vector3d& p, std::size_t j) {
  if (!p.allFinite())
    invalid(where, "kernel " + std::to_string(j) + " has a non-finite position (" + number(p.x()) + ", " +
                       number(p.y()) + ", " + number(p.z()) + ")");
}

Eigen::Quaterniond checked_rotation(const char* where, const Eigen::Quaterniond& q, std::size_t j) {
  const double n = q.norm();
  if (!std::isfinite(n) || std::abs(n - 1.0) > 1e-6)
    invalid(where, "kernel " + std::to_string(j) + " has a quaternion of norm " + number(n) + " (must be unit)");
  // Already unit to rounding: keep it bit for bit (normalising again is not idempotent in
  // floating point, and saved models must reload exactly).
  if (std::abs(n - 1.0) <= 4 * std::numeric_limits<double>::epsilon()) return q;
  return q.normalized();
}

}  // namespace

// ---------------------------------------------------------------------------------------
// PositionGrid: kernels sorted cell by cell (x fastest), so that the cells of one grid row
// that meet the query ball form one contiguous index range. Cells are r/2 wide in y and z
// (so at most 5 × 5 rows meet the ball: CandidateRanges::kMax) and r/8 along x, where a
// row's range is clipped to the ball's chord at that finer granularity at no cost in ranges.

class PositionGrid {
 public:
  PositionGrid(const std::vector<Eigen::Vector3d>& positions, double radius) : radius_(radius) {
    Eigen::Vector3d lo = positions.front(), hi = positions.front();
    for (const auto& p : positions) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    origin_ = lo;
    const Eigen::Vector3d extent = hi - lo;
    const double base = std::max(radius / kSubdivisions, std::numeric_limits<double>::min());
    cell_ = Eigen::Vector3d(base / kRowSubdivisions, base, base);
    // Bound the number of cells; larger cells stay correct (the ball test uses the radius).
    const double limit = std::max(4096.0, 4.0 * kRowSubdivisions * static_cast<double>(positions.size()));
    for (;;) {
      double cells = 1.0;
      for (int a = 0; a < 3; ++a) cells *= std::floor(extent[a] / cell_[a]) + 1.0;
      if (cells <= limit) break;
      cell_ *= 1.5;
    }
    inv_cell_ = cell_.cwiseInverse();
    for (int a = 0; a < 3; ++a) n_[a] = static_cast<int>(std::floor(extent[a] / cell_[a])) + 1;
    const std::size_t cells = static_cast<std::size_t>(n_[0]) * n_[1] * n_[2];
    std::vector<std::uint32_t> cell_of(positions.size());
    std::vector<std::uint32_t> count(cells + 1, 0);
    for (std::size_t j = 0; j < positions.size(); ++j) {
      int idx[3];
      for (int a = 0; a < 3; ++a) {
        const double f = std::floor((positions[j][a] - origin_[a]) * inv_cell_[a]);
        idx[a] = static_cast<int>(std::min(std::max(f, 0.0), static_cast<double>(n_[a] - 1)));
      }
      cell_of[j] = static_cast<std::uint32_t>(idx[0] + n_[0] * (idx[1] + static_cast<std::size_t>(n_[1]) * idx[2]));
      ++count[cell_of[j] + 1];
    }
    std::partial_sum(count.begin(), count.end(), count.begin());
    cell_start_ = count;  // cell c holds [cell_start_[c], cell_start_[c + 1])
    order_.resize(positions.size());
    std::vector<std::uint32_t> next(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t j = 0; j < positions.size(); ++j) order_[next[cell_of[j]]++] = static_cast<std::uint32_t>(j);
  }

  /// Evaluation position → index into the caller's kernel list.
  const std::vector<std::uint32_t>& order() const { return order_; }

  detail::CandidateRanges candidates(const Eigen::Vector3d& p) const {
    detail::CandidateRanges out;
    // Slightly enlarged so that rounding never drops a kernel on the cut-off sphere; the
    // caller's exact distance test decides.
    const double r = radius_ * (1.0 + 1e-12);
    const double r2 = r * r;
    int lo[3], hi[3];
    for (int a = 1; a < 3; ++a) {
      const double f0 = (p[a] - r - origin_[a]) * inv_cell_[a], f1 = (p[a] + r - origin_[a]) * inv_cell_[a];
      if (!(f1 >= 0.0) || !(f0 < n_[a])) return out;  // outside the grid (or NaN)
      lo[a] = static_cast<int>(std::max(0.0, std::floor(f0)));
      hi[a] = static_cast<int>(std::min(static_cast<double>(n_[a] - 1), std::floor(f1)));
    }
    for (int iz = lo[2]; iz <= hi[2]; ++iz) {
      const double z0 = origin_.z() + iz * cell_.z();
      const double ez = std::max({0.0, z0 - p.z(), p.z() - (z0 + cell_.z())});
      for (int iy = lo[1]; iy <= hi[1]; ++iy) {
        const double y0 = origin_.y() + iy * cell_.y();
        const double ey = std::max({0.0, y0 - p.y(), p.y() - (y0 + cell_.y())});
        const double rem = r2 - ey * ey - ez * ez;
        if (rem < 0.0) continue;
        const double h = std::sqrt(rem);
        const double f0 = (p.x() - h - origin_.x()) * inv_cell_.x(), f1 = (p.x() + h - origin_.x()) * inv_cell_.x();
        if (!(f1 >= 0.0) || !(f0 < n_[0])) continue;
        const int x0 = static_cast<int>(std::max(0.0, std::floor(f0)));
        const int x1 = static_cast<int>(std::min(static_cast<double>(n_[0] - 1), std::floor(f1)));
        const std::size_t row = static_cast<std::size_t>(n_[0]) * (iy + static_cast<std::size_t>(n_[1]) * iz);
        const std::uint32_t b = cell_start_[row + x0], e = cell_start_[row + x1 + 1];
        if (b == e) continue;
        if (out.count > 0 && out.bounds[2 * out.count - 1] == b) {
          out.bounds[2 * out.count - 1] = e;  // adjacent to the previous range: merge
        } else if (out.count < detail::CandidateRanges::kMax) {
          out.add(b, e);
        } else {  // cannot happen with y and z cells ≥ r/2; stay correct if it does
          out.bounds[2 * out.count - 1] = e;
        }
      }
    }
    return out;
  }

 private:
  double radius_;
  Eigen::Vector3d origin_;
  Eigen::Vector3d cell_ = Eigen::Vector3d::Zero(), inv_cell_ = Eigen::Vector3d::Zero();
  int n_[3] = {1, 1, 1};
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> order_;
};

namespace {

detail::CandidateRanges all_kernels(std::size_t n) {
  detail::CandidateRanges out;
  out.add(0, static_cast<std::uint32_t>(n));
  return out;
}

/// Fills the pose part of `arrays` in the grid's order (or the given order when exact).
template <typename PoseAt>
void fill_pose_arrays(detail::KernelArrays& arrays, const std::vector<std::uint32_t>& order,
                      const std::vector<double>& log_w, PoseAt pose_at) {
  const std::size_t n = order.size();
  arrays.count = n;
  // Padded: the vector code reads up to 3 entries past a range's end (masked off).
  for (auto* v : {&arrays.px, &arrays.py, &arrays.pz, &arrays.qx, &arrays.qy, &arrays.qz, &arrays.qw, &arrays.log_w})
    v->assign(n + detail::KernelArrays::kPadding, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const Pose& s = pose_at(order[i]);
    arrays.px[i] = s.position.x();
    arrays.py[i] = s.position.y();
    arrays.pz[i] = s.position.z();
    arrays.qx[i] = s.rotation.x();
    arrays.qy[i] = s.rotation.y();
    arrays.qz[i] = s.rotation.z();
    arrays.qw[i] = s.rotation.w();
    arrays.log_w[i] = log_w[order[i]];
  }
}


detail::EvalQuery query_of(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  detail::EvalQuery e{};
  e.px = p.x();
  e.py = p.y();
  e.pz = p.z();
  e.qx = q.x();
  e.qy = q.y();
  e.qz = q.z();
  e.qw = q.w();
  return e;
}

/// The kernels' evaluation order: cell by cell of a grid with the cut-off's cells (or, when
/// exact, 5 σ_p cells, so that consecutive kernels are close and far chunks are skipped).
std::unique_ptr<PositionGrid> make_grid(const std::vector<Eigen::Vector3d>& positions, double cutoff_sigmas,
                                        double sigma, std::vector<std::uint32_t>& order) {
  auto grid = std::make_unique<PositionGrid>(positions, (cutoff_sigmas > 0.0 ? cutoff_sigmas : 5.0) * sigma);
  order = grid->order();
  if (cutoff_sigmas > 0.0) return grid;
  return nullptr;
}

Pose sample_kernel_pose(const Pose& centre, double sigma_position, double kappa, Rng& rng) {
  Pose s;
  s.position = centre.position + sigma_position * rng.normal_vector<3>();
  s.rotation = sample_theta(centre.rotation, kappa, rng);
  return s;
}

}  // namespace

namespace detail {
void throw_dimension_mismatch(long rows, int dimension) {
  invalid("VectorDensity::log_pdf", "query has " + std::to_string(rows) + " entries, density dimension is " +
                                        std::to_string(dimension));
}
}  // namespace detail

// ---------------------------------------------------------------------------------------
// FeatureDensity

FeatureDensity::FeatureDensity(std::vector<Feature> kernels, std::vector<double> weights, Bandwidth bandwidth,
                               Truncation truncation)
    : kernels_(std::move(kernels)), bandwidth_(bandwidth), truncation_(truncation) {
  initialise(std::move(weights));
}

FeatureDensity::FeatureDensity(std::vector<Feature> kernels, Bandwidth bandwidth, Truncation truncation)
    : kernels_(std::move(kernels)), bandwidth_(bandwidth), truncation_(truncation) {
  initialise(std::vector<double>(kernels_.size(), 1.0));  // Eq. 12: w_j = 1/K
}

void FeatureDensity::initialise(std::vector<double> weights) {
  constexpr const char* where = "FeatureDensity";
  weights_ = normalised_weights(where, std::move(weights), kernels_.size());
  check_positive(where, "Bandwidth::position", bandwidth_.position);
  check_positive(where, "Bandwidth::kappa", bandwidth_.kappa);
  check_positive(where, "Bandwidth::descriptor", bandwidth_.descriptor);
  check_truncation(where, truncation_);
  std::vector<Eigen::Vector3d> positions(kernels_.size());
  for (std::size_t j = 0; j < kernels_.size(); ++j) {
    Feature& f = kernels_[j];
    check_position(where, f.pose.position, j);
    f.pose.rotation = checked_rotation(where, f.pose.rotation, j);
    if (!f.r.allFinite()) invalid(where, "kernel " + std::to_string(j) + " has a non-finite descriptor");
    positions[j] = f.pose.position;
  }
  log_weights_ = logs_of(weights_);
  cumulative_ = cumulative_of(weights_);
  std::vector<std::uint32_t> order;
  grid_ = make_grid(positions, truncation_.cutoff_sigmas, bandwidth_.position, order);
  fill_pose_arrays(arrays_, order, log_weights_, [this](std::uint32_t j) -> const Pose& { return kernels_[j].pose; });
  arrays_.r0.assign(order.size() + detail::KernelArrays::kPadding, 0.0);
  arrays_.r1.assign(order.size() + detail::KernelArrays::kPadding, 0.0);
  for (std::size_t i = 0; i < order.size(); ++i) {
    arrays_.r0[i] = kernels_[order[i]].r.x();
    arrays_.r1[i] = kernels_[order[i]].r.y();
  }
  log_normaliser_ = log_gaussian_normaliser(3, bandwidth_.position) + log_c4(bandwidth_.kappa) - kLog2 +
                    log_gaussian_normaliser(2, bandwidth_.descriptor);
}

FeatureDensity::~FeatureDensity() = default;
FeatureDensity::FeatureDensity(FeatureDensity&&) noexcept = default;
FeatureDensity& FeatureDensity::operator=(FeatureDensity&&) noexcept = default;
FeatureDensity::FeatureDensity(const FeatureDensity& o)
    : kernels_(o.kernels_),
      weights_(o.weights_),
      log_weights_(o.log_weights_),
      cumulative_(o.cumulative_),
      bandwidth_(o.bandwidth_),
      truncation_(o.truncation_),
      grid_(o.grid_ ? std::make_unique<PositionGrid>(*o.grid_) : nullptr),
      arrays_(o.arrays_),
      log_normaliser_(o.log_normaliser_) {}
FeatureDensity& FeatureDensity::operator=(const FeatureDensity& o) {
  if (this != &o) *this = FeatureDensity(o);
  return *this;
}

detail::CandidateRanges FeatureDensity::candidates(const Eigen::Vector3d& p) const {
  return grid_ ? grid_->candidates(p) : all_kernels(arrays_.size());
}

double FeatureDensity::log_pdf(const Feature& x) const {
  const Pose& v = x.pose;
  if (v.position.hasNaN() || v.rotation.coeffs().hasNaN() || x.r.hasNaN()) return kNaN;
  const double p = bandwidth_.position, sr = bandwidth_.descriptor;
  const double cutoff = truncation_.cutoff_sigmas * p;
  detail::EvalQuery e = query_of(v.position, v.rotation);
  e.r0 = x.r.x();
  e.r1 = x.r.y();
  e.cutoff_sq = grid_ ? cutoff * cutoff : kInf;
  e.inv_two_sigma_sq = 0.5 / (p * p);
  e.kappa = bandwidth_.kappa;
  e.inv_two_sigma_r_sq = 0.5 / (sr * sr);
  const detail::CandidateRanges ranges = candidates(v.position);
  detail::prefetch_kernels(arrays_, ranges, true);
  return detail::log_sum_kernels(arrays_, ranges, e, true) + log_normaliser_;  // Eq. 2 with Eq. 4
}

double FeatureDensity::log_marginal_descriptor(const Eigen::Vector2d& r) const {
  if (r.hasNaN()) return kNaN;
  // Eq. 8: the position and orientation factors integrate to one.
  const double inv = 0.5 / (bandwidth_.descriptor * bandwidth_.descriptor);
  LogSumExp acc;
  for (std::size_t j = 0; j < kernels_.size(); ++j) acc.add(log_weights_[j] - (r - kernels_[j].r).squaredNorm() * inv);
  return acc.value() + log_gaussian_normaliser(2, bandwidth_.descriptor);
}

std::vector<double> FeatureDensity::conditional_weights(const Eigen::Vector2d& r) const {
  if (!r.allFinite()) invalid("FeatureDensity::conditional_weights", "descriptor must be finite");
  // Eq. 10: w_j N2(r | r_j) / Σ_k w_k N2(r | r_k), normalised in the log domain.
  const double inv = 0.5 / (bandwidth_.descriptor * bandwidth_.descriptor);
  std::vector<double> w(kernels_.size());
  double m = -kInf;
  for (std::size_t j = 0; j < kernels_.size(); ++j) {
    w[j] = log_weights_[j] - (r - kernels_[j].r).squaredNorm() * inv;
    m = std::max(m, w[j]);
  }
  double sum = 0.0;
  for (double& x : w) sum += (x = std::exp(x - m));
  for (double& x : w) x /= sum;
  return w;
}

Feature FeatureDensity::sample(Rng& rng) const {
  const Feature& c = kernels_[pick(cumulative_, rng)];
  Feature x;
  x.pose = sample_kernel_pose(c.pose, bandwidth_.position, bandwidth_.kappa, rng);
  x.r = c.r + bandwidth_.descriptor * rng.normal_vector<2>();
  return x;
}

Pose FeatureDensity::sample_pose_given_descriptor(const Eigen::Vector2d& r, Rng& rng) const {
  if (!r.allFinite()) invalid("FeatureDensity::sample_pose_given_descriptor", "descriptor must be finite");
  // Eq. 10: a kernel with probability ∝ w_j N2(r | r_j), then its pose factors.
  thread_local std::vector<double> running;
  running.resize(kernels_.size());
  const double inv = 0.5 / (bandwidth_.descriptor * bandwidth_.descriptor);
  double m = -kInf;
  for (std::size_t j = 0; j < kernels_.size(); ++j) {
    running[j] = log_weights_[j] - (r - kernels_[j].r).squaredNorm() * inv;
    m = std::max(m, running[j]);
  }
  double sum = 0.0;
  for (double& x : running) x = (sum += std::exp(x - m));
  const Feature& c = kernels_[pick(running, rng)];
  return sample_kernel_pose(c.pose, bandwidth_.position, bandwidth_.kappa, rng);
}

double FeatureDensity::truncation_bound() const {
  if (!grid_) return 0.0;
  const double n = truncation_.cutoff_sigmas;
  return std::exp(-0.5 * n * n + log_gaussian_normaliser(3, bandwidth_.position) + log_c4(bandwidth_.kappa) +
                  log_cosh(bandwidth_.kappa) + log_gaussian_normaliser(2, bandwidth_.descriptor));
}

// ---------------------------------------------------------------------------------------
// PoseDensity

PoseDensity::PoseDensity(std::vector<Pose> kernels, std::vector<double> weights, double sigma_position, double kappa,
                         Truncation truncation)
    : kernels_(std::move(kernels)), sigma_position_(sigma_position), kappa_(kappa), truncation_(truncation) {
  constexpr const char* where = "PoseDensity";
  weights_ = normalised_weights(where, std::move(weights), kernels_.size());
  check_positive(where, "sigma_position", sigma_position_);
  check_positive(where, "kappa", kappa_);
  check_truncation(where, truncation_);
  std::vector<Eigen::Vector3d> positions(kernels_.size());
  for (std::size_t j = 0; j < kernels_.size(); ++j) {
    check_position(where, kernels_[j].position, j);
    kernels_[j].rotation = checked_rotation(where, kernels_[j].rotation, j);
    positions[j] = kernels_[j].position;
  }
  log_weights_ = logs_of(weights_);
  cumulative_ = cumulative_of(weights_);
  std::vector<std::uint32_t> order;
  grid_ = make_grid(positions, truncation_.cutoff_sigmas, sigma_position_, order);
  const double cutoff = truncation_.cutoff_sigmas * sigma_position_;
  cutoff_sq_ = grid_ ? cutoff * cutoff : kInf;
  fill_pose_arrays(arrays_, order, log_weights_, [this](std::uint32_t j) -> const Pose& { return kernels_[j]; });
  log_normaliser_ = log_gaussian_normaliser(3, sigma_position_) + log_c4(kappa_) - kLog2;
  inv_two_sigma_sq_ = 0.5 / (sigma_position_ * sigma_position_);
}

PoseDensity::~PoseDensity() = default;
PoseDensity::PoseDensity(PoseDensity&&) noexcept = default;
PoseDensity& PoseDensity::operator=(PoseDensity&&) noexcept = default;
PoseDensity::PoseDensity(const PoseDensity& o)
    : kernels_(o.kernels_),
      weights_(o.weights_),
      log_weights_(o.log_weights_),
      cumulative_(o.cumulative_),
      sigma_position_(o.sigma_position_),
      kappa_(o.kappa_),
      truncation_(o.truncation_),
      grid_(o.grid_ ? std::make_unique<PositionGrid>(*o.grid_) : nullptr),
      arrays_(o.arrays_),
      log_normaliser_(o.log_normaliser_),
      inv_two_sigma_sq_(o.inv_two_sigma_sq_),
      cutoff_sq_(o.cutoff_sq_) {}
PoseDensity& PoseDensity::operator=(const PoseDensity& o) {
  if (this != &o) *this = PoseDensity(o);
  return *this;
}

detail::CandidateRanges PoseDensity::candidates(const Eigen::Vector3d& p) const {
  return grid_ ? grid_->candidates(p) : all_kernels(arrays_.size());
}

double PoseDensity::log_pdf_value(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) const {
  if (p.hasNaN() || q.coeffs().hasNaN()) return kNaN;
  detail::EvalQuery e = query_of(p, q);
  e.cutoff_sq = cutoff_sq_;
  e.inv_two_sigma_sq = inv_two_sigma_sq_;
  e.kappa = kappa_;
  const detail::CandidateRanges ranges = candidates(p);
  detail::prefetch_kernels(arrays_, ranges, false);
  return detail::log_sum_kernels(arrays_, ranges, e, false) + log_normaliser_;  // Eq. 18
}

double PoseDensity::log_pdf(const Pose& s) const { return log_pdf_value(s.position, s.rotation); }

const std::vector<detail::CandidateRanges>& PoseDensity::request(const PoseDensity* const* densities,
                                                                const Pose* const* poses, std::size_t n) {
  thread_local std::vector<detail::CandidateRanges> ranges;
  ranges.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Pose& s = *poses[i];
    if (s.position.hasNaN() || s.rotation.coeffs().hasNaN()) continue;
    ranges[i] = densities[i]->candidates(s.position);
    detail::prefetch_kernels(densities[i]->arrays_, ranges[i], false);
  }
  return ranges;
}

detail::EvalQuery PoseDensity::query(const Pose& s) const {
  detail::EvalQuery e = query_of(s.position, s.rotation);
  e.cutoff_sq = cutoff_sq_;
  e.inv_two_sigma_sq = inv_two_sigma_sq_;
  e.kappa = kappa_;
  return e;
}

void PoseDensity::log_pdf_each(const PoseDensity* const* densities, const Pose* const* poses, std::size_t n,
                               double* out) {
  const std::vector<detail::CandidateRanges>& ranges = request(densities, poses, n);
  for (std::size_t i = 0; i < n; ++i) {
    const PoseDensity& d = *densities[i];
    const Pose& s = *poses[i];
    if (s.position.hasNaN() || s.rotation.coeffs().hasNaN()) {
      out[i] = kNaN;
      continue;
    }
    out[i] = detail::log_sum_kernels(d.arrays_, ranges[i], d.query(s), false) + d.log_normaliser_;  // Eq. 18
  }
}

void PoseDensity::log_pdf_and_gradient_each(const PoseDensity* const* densities, const Pose* const* poses,
                                            std::size_t n, double* out, Eigen::Matrix<double, 7, 1>* gradients) {
  const std::vector<detail::CandidateRanges>& ranges = request(densities, poses, n);
  for (std::size_t i = 0; i < n; ++i) {
    const PoseDensity& d = *densities[i];
    const Pose& s = *poses[i];
    gradients[i].setZero();
    if (s.position.hasNaN() || s.rotation.coeffs().hasNaN()) {
      out[i] = kNaN;
      continue;
    }
    out[i] = detail::log_sum_kernels_gradient(d.arrays_, ranges[i], d.query(s), gradients[i].data()) +
             d.log_normaliser_;  // Eq. 18
  }
}

double PoseDensity::log_pdf_and_gradient(const Eigen::Vector3d& p, const Eigen::Quaterniond& q,
                                         Eigen::Matrix<double, 7, 1>& gradient) const {
  gradient.setZero();
  if (p.hasNaN() || q.coeffs().hasNaN()) return kNaN;
  const detail::CandidateRanges ranges = candidates(p);
  detail::prefetch_kernels(arrays_, ranges, false);
  return detail::log_sum_kernels_gradient(arrays_, ranges, query(Pose(p, q)), gradient.data()) + log_normaliser_;  // Eq. 18
}

Pose PoseDensity::sample(Rng& rng) const {
  return sample_kernel_pose(kernels_[pick(cumulative_, rng)], sigma_position_, kappa_, rng);
}

double PoseDensity::truncation_bound() const {
  if (!grid_) return 0.0;
  const double n = truncation_.cutoff_sigmas;
  return std::exp(-0.5 * n * n + log_gaussian_normaliser(3, sigma_position_) + log_c4(kappa_) + log_cosh(kappa_));
}

// ---------------------------------------------------------------------------------------
// VectorDensity

VectorDensity::VectorDensity(std::vector<Eigen::VectorXd> kernels, std::vector<double> weights, double sigma)
    : kernels_(std::move(kernels)), sigma_(sigma) {
  constexpr const char* where = "VectorDensity";
  weights_ = normalised_weights(where, std::move(weights), kernels_.size());
  check_positive(where, "sigma", sigma_);
  dimension_ = static_cast<int>(kernels_.front().size());
  if (dimension_ < 1) invalid(where, "kernels must have at least one dimension");
  centres_.resize(dimension_, static_cast<Eigen::Index>(kernels_.size()));
  for (std::size_t j = 0; j < kernels_.size(); ++j) {
    if (kernels_[j].size() != dimension_)
      invalid(where, "kernel " + std::to_string(j) + " has dimension " + std::to_string(kernels_[j].size()) +
                         ", kernel 0 has " + std::to_string(dimension_));
    if (!kernels_[j].allFinite()) invalid(where, "kernel " + std::to_string(j) + " is not finite");
    centres_.col(static_cast<Eigen::Index>(j)) = kernels_[j];
  }
  log_weights_ = logs_of(weights_);
  cumulative_ = cumulative_of(weights_);
  log_normaliser_ = log_gaussian_normaliser(dimension_, sigma_);
}

double VectorDensity::log_pdf(const Eigen::VectorXd& x) const { return log_pdf<Eigen::VectorXd>(x); }

Eigen::VectorXd VectorDensity::sample(Rng& rng) const {
  const Eigen::VectorXd& c = kernels_[pick(cumulative_, rng)];
  Eigen::VectorXd x(dimension_);
  for (int i = 0; i < dimension_; ++i) x[i] = c[i] + sigma_ * rng.normal();
  return x;
}

// ---------------------------------------------------------------------------------------

std::size_t sample_index(const std::vector<double>& weights, Rng& rng) {
  constexpr const char* where = "sample_index";
  if (weights.empty()) invalid(where, "no weights");
  double total = 0.0;
  for (std::size_t j = 0; j < weights.size(); ++j) {
    if (!(weights[j] >= 0.0) || !std::isfinite(weights[j]))
      invalid(where, "weight " + std::to_string(j) + " is " + number(weights[j]) + " (weights must be finite and >= 0)");
    total += weights[j];
  }
  if (!(total > 0.0) || !std::isfinite(total)) invalid(where, "weights sum to " + number(total));
  const double u = rng.uniform() * total;
  double run = 0.0;
  std::size_t last_positive = 0;
  for (std::size_t j = 0; j < weights.size(); ++j) {
    if (weights[j] > 0.0) last_positive = j;
    run += weights[j];
    if (u < run) return j;
  }
  return last_positive;
}

}  // namespace basin::density
