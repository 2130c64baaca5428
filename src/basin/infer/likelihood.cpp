#include "basin/infer/likelihood.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <ceres/jet.h>

#include "basin/hand/kinematics.hpp"

namespace basin::infer {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kBoundsTolerance = 1e-9;
constexpr double kCollisionStep = 1e-6;  // central-difference step of W's gradient
constexpr double kPi = 3.14159265358979323846;

[[noreturn]] void bad(const std::string& where, const std::string& what) {
  throw std::invalid_argument(where + ": " + what);
}

/// The Jet gradient of the differentiable part, N derivatives per pass (several passes
/// when the dimension exceeds N). Returns config + query; fills d(config+query)/dx into
/// g_total and d(config)/dx into g_config.
template <int N>
double jet_gradient(const GraspLikelihood& likelihood, const Eigen::VectorXd& x, double* config, Eigen::VectorXd& g_total,
                    Eigen::VectorXd& g_config) {
  using J = ceres::Jet<double, N>;
  const int n = static_cast<int>(x.size());
  std::vector<J> xj(static_cast<std::size_t>(n));
  double value = 0.0;
  for (int begin = 0; begin < n; begin += N) {
    const int end = std::min(n, begin + N);
    for (int i = 0; i < n; ++i) xj[static_cast<std::size_t>(i)] = (i >= begin && i < end) ? J(x[i], i - begin) : J(x[i]);
    J c;
    const J f = likelihood.differentiable_cost(xj.data(), &c, static_cast<J*>(nullptr));
    value = f.a;
    *config = c.a;
    for (int i = begin; i < end; ++i) {
      g_total[i] = f.v[i - begin];
      g_config[i] = c.v[i - begin];
    }
  }
  return value;
}

/// log Q_i at a link pose (Eq. 18): double directly; for a Jet, the chain rule through the
/// link pose — log Q and its 7 partial derivatives (Jet<7> inside QueryDensity) times the
/// pose's derivatives — so the density's kernel sum runs on 7 derivatives, not 6 + D.
inline double query_log_pdf(const QueryDensity& q, const PoseT<double>& s) { return q.log_pdf(s.position, s.rotation); }

template <int N>
ceres::Jet<double, N> query_log_pdf(const QueryDensity& q, const PoseT<ceres::Jet<double, N>>& s) {
  const Eigen::Vector3d p(s.position.x().a, s.position.y().a, s.position.z().a);
  const Eigen::Quaterniond r(s.rotation.w().a, s.rotation.x().a, s.rotation.y().a, s.rotation.z().a);
  Eigen::Matrix<double, 7, 1> g;
  ceres::Jet<double, N> out(q.log_pdf_gradient(p, r, g));
  out.v = g[0] * s.position.x().v + g[1] * s.position.y().v + g[2] * s.position.z().v + g[3] * s.rotation.x().v +
          g[4] * s.rotation.y().v + g[5] * s.rotation.z().v + g[6] * s.rotation.w().v;
  return out;
}

/// [v]×, the cross-product matrix.
Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

/// The right Jacobian of SO(3)'s exponential: dExp(ω)[δ] = Exp(ω)·[J_r(ω) δ]×.
Eigen::Matrix3d right_jacobian(const Eigen::Vector3d& omega) {
  const double theta_sq = omega.squaredNorm();
  const Eigen::Matrix3d w = skew(omega);
  if (theta_sq < 1e-10) return Eigen::Matrix3d::Identity() - 0.5 * w + (1.0 / 6.0) * w * w;
  const double theta = std::sqrt(theta_sq);
  return Eigen::Matrix3d::Identity() - ((1.0 - std::cos(theta)) / theta_sq) * w +
         ((theta - std::sin(theta)) / (theta_sq * theta)) * w * w;
}

/// −log C(h) of Eq. 17 and its gradient, in double (C an isotropic Gaussian mixture).
double config_and_gradient(const density::VectorDensity& c, const Eigen::Map<const Eigen::VectorXd>& h,
                           Eigen::Ref<Eigen::VectorXd> gradient) {
  const Eigen::VectorXd hv = h;
  const double v = -c.log_pdf(hv);
  const double inv_sigma_sq = 1.0 / (c.sigma() * c.sigma());
  double m = -kInf;
  std::vector<double> t(c.size());
  for (std::size_t j = 0; j < c.size(); ++j) {
    t[j] = c.weights()[j] > 0 ? std::log(c.weights()[j]) - 0.5 * (hv - c.kernels()[j]).squaredNorm() * inv_sigma_sq
                              : -kInf;
    m = std::max(m, t[j]);
  }
  gradient.setZero();
  if (m == -kInf) return v;
  double sum = 0.0;
  for (std::size_t j = 0; j < c.size(); ++j) {
    if (t[j] == -kInf) continue;
    const double e = std::exp(t[j] - m);
    sum += e;
    gradient += e * (hv - c.kernels()[j]) * inv_sigma_sq;  // −∂/∂h log N = (h − h_j)/σ²
  }
  gradient /= sum;
  return v;
}

}  // namespace

const char* to_string(Objective objective) {
  switch (objective) {
    case Objective::kEq21: return "eq21";
    case Objective::kEq22: return "eq22";
    case Objective::kEq24: return "eq24";
  }
  return "?";
}

Objective objective_from_string(const std::string& name) {
  if (name == "eq21") return Objective::kEq21;
  if (name == "eq22") return Objective::kEq22;
  if (name == "eq24") return Objective::kEq24;
  throw std::invalid_argument("unknown objective '" + name + "'; valid: eq21, eq22, eq24");
}

void LikelihoodOptions::validate() const {
  const char* w = "LikelihoodOptions";
  if (!(translation_bound > 0) || !std::isfinite(translation_bound))
    bad(w, "translation_bound must be finite and > 0, got " + std::to_string(translation_bound));
  if (!(rotation_bound > 0) || !(rotation_bound <= kPi))
    bad(w, "rotation_bound must be in (0, pi], got " + std::to_string(rotation_bound));
  if (!(collision_alpha > 0) || !std::isfinite(collision_alpha))
    bad(w, "collision_alpha must be finite and > 0, got " + std::to_string(collision_alpha));
  if (collision_waypoints < 0) bad(w, "collision_waypoints must be >= 0 (0: every waypoint), got " + std::to_string(collision_waypoints));
}

double LikelihoodTerms::cost(Objective objective) const {
  switch (objective) {
    case Objective::kEq21: return eq21();
    case Objective::kEq22: return eq22();
    case Objective::kEq24: return normalised();
  }
  return kInf;
}

// --- trajectory warp (Sec. VI.C, Fig. 4) ----------------------------------------------------

double warp_ramp(double fraction) {
  const double f = std::clamp(fraction, 0.0, 1.0);
  return f * f * (3.0 - 2.0 * f);
}

namespace {

double waypoint_fraction(std::size_t k, std::size_t n) {
  return n < 2 ? 1.0 : static_cast<double>(k) / static_cast<double>(n - 1);
}

/// h_c(k) = clamp(h_c^traj(k) + s(f_k)·(h_c − h_c^traj(N−1))), into `out` (sized by the caller's
/// first call; no allocation once it has the hand's size).
void warped_configuration(const hand::HandModel& hand, const learn::ReachTrajectory& trajectory, std::size_t k,
                          const Eigen::VectorXd& configuration, Eigen::VectorXd& out) {
  const std::size_t n = trajectory.size();
  const double s = warp_ramp(waypoint_fraction(k, n));
  out = trajectory.configuration[k] + s * (configuration - trajectory.configuration[n - 1]);
  out = out.cwiseMax(hand.lower_limits()).cwiseMin(hand.upper_limits());
}

Eigen::VectorXd warped_configuration(const hand::HandModel& hand, const learn::ReachTrajectory& trajectory,
                                     std::size_t k, const Eigen::VectorXd& configuration) {
  Eigen::VectorXd out;
  warped_configuration(hand, trajectory, k, configuration, out);
  return out;
}

}  // namespace

WarpedTrajectory warp_trajectory(const hand::HandModel& hand, const learn::ReachTrajectory& trajectory,
                                 const Pose& world_T_wrist, const Eigen::VectorXd& configuration) {
  const std::size_t n = trajectory.size();
  if (n == 0) bad("warp_trajectory", "the trajectory has no waypoints");
  if (trajectory.configuration.size() != n || trajectory.motor.size() != n)
    bad("warp_trajectory", "the trajectory's wrist, configuration and motor sizes differ");
  if (configuration.size() != hand.num_dofs())
    bad("warp_trajectory", "configuration has " + std::to_string(configuration.size()) + " entries, the hand " +
                               std::to_string(hand.num_dofs()));
  WarpedTrajectory out;
  for (std::size_t k = 0; k < n; ++k) {
    if (trajectory.configuration[k].size() != hand.num_dofs())
      bad("warp_trajectory", "trajectory configuration " + std::to_string(k) + " has the wrong size");
    out.t.push_back(trajectory.duration * waypoint_fraction(k, n));
    out.world_T_wrist.push_back((world_T_wrist * trajectory.final_T_wrist[k]).normalized());
    out.configuration.push_back(warped_configuration(hand, trajectory, k, configuration));
    out.motor.push_back(trajectory.motor[k]);
  }
  return out;
}

// --- GraspLikelihood ------------------------------------------------------------------------

GraspLikelihood::GraspLikelihood(const LikelihoodContext& context, const learn::ReachTrajectory& trajectory,
                                 const Pose& world_T_reference, const LikelihoodOptions& options)
    : context_(context), trajectory_(&trajectory), world_T_reference_(world_T_reference), options_(options) {
  const char* w = "GraspLikelihood";
  options.validate();
  if (!context.hand) bad(w, "no hand model");
  if (!context.configuration_model) bad(w, "no configuration model");
  if (!context.queries || context.queries->empty()) bad(w, "no query densities");
  if (!(context.query_weight >= 1.0) || !std::isfinite(context.query_weight))
    bad(w, "query_weight (N_Q^max / N_Q^g) must be finite and >= 1, got " + std::to_string(context.query_weight));
  dofs_ = context.hand->num_dofs();
  if (context.configuration_model->dimension() != dofs_)
    bad(w, "the configuration model has dimension " + std::to_string(context.configuration_model->dimension()) +
               ", the hand " + std::to_string(dofs_) + " coordinates");
  for (const QueryDensity& q : *context.queries)
    if (q.link() < 0 || q.link() >= context.hand->num_links())
      bad(w, "query density of link " + std::to_string(q.link()) + " ('" + q.link_name() + "') is not a link of the hand");
  const std::size_t n = trajectory.size();
  if (n == 0) bad(w, "the trajectory has no waypoints");
  if (trajectory.configuration.size() != n || trajectory.motor.size() != n)
    bad(w, "the trajectory's wrist, configuration and motor sizes differ");
  for (const Eigen::VectorXd& q : trajectory.configuration)
    if (q.size() != dofs_) bad(w, "a trajectory configuration has " + std::to_string(q.size()) + " entries, the hand " + std::to_string(dofs_));
  // W's waypoints: the last n − 1 of the reach (up to the wrist's arrival) and the final.
  const Pose& last = trajectory.final_T_wrist.back();
  std::size_t arrival = n - 1;
  for (std::size_t k = 0; k < n; ++k)
    if ((trajectory.final_T_wrist[k].position - last.position).norm() <= 1e-3 &&
        rotation_angle(trajectory.final_T_wrist[k].rotation, last.rotation) <= 1e-2) {
      arrival = k;
      break;
    }
  std::vector<std::size_t> ks;
  if (options.collision_waypoints == 0) {
    // The whole trajectory (the default, the paper's "entire reach to grasp trajectory").
    for (std::size_t k = 0; k < n; ++k) ks.push_back(k);
  } else {
    // n − 1 reach waypoints and the final; n when the reach itself ends at the final waypoint.
    const std::size_t reach = static_cast<std::size_t>(options.collision_waypoints) - (arrival == n - 1 ? 0 : 1);
    for (std::size_t k = arrival + 1 > reach ? arrival + 1 - reach : 0; k <= arrival; ++k) ks.push_back(k);
    if (ks.empty() || ks.back() != n - 1) ks.push_back(n - 1);
  }
  for (std::size_t i = 0; i < ks.size(); ++i)
    collision_waypoints_.emplace_back(ks[i], static_cast<double>(i + 1) / static_cast<double>(ks.size()));
}

opt::Bounds GraspLikelihood::bounds() const {
  opt::Bounds b;
  b.lower.resize(dimension());
  b.upper.resize(dimension());
  b.lower.head<3>().setConstant(-options_.translation_bound);
  b.upper.head<3>().setConstant(options_.translation_bound);
  b.lower.segment<3>(3).setConstant(-options_.rotation_bound);
  b.upper.segment<3>(3).setConstant(options_.rotation_bound);
  b.lower.tail(dofs_) = context_.hand->lower_limits();
  b.upper.tail(dofs_) = context_.hand->upper_limits();
  return b;
}

bool GraspLikelihood::inside(const Eigen::VectorXd& x) const {
  if (x.size() != dimension())
    bad("GraspLikelihood", "x has " + std::to_string(x.size()) + " entries, expected " + std::to_string(dimension()));
  if (!x.allFinite()) return false;
  for (int i = 0; i < 3; ++i)
    if (std::abs(x[i]) > options_.translation_bound + kBoundsTolerance ||
        std::abs(x[3 + i]) > options_.rotation_bound + kBoundsTolerance)
      return false;
  const Eigen::VectorXd& lo = context_.hand->lower_limits();
  const Eigen::VectorXd& hi = context_.hand->upper_limits();
  for (int i = 0; i < dofs_; ++i)
    if (x[6 + i] < lo[i] - kBoundsTolerance || x[6 + i] > hi[i] + kBoundsTolerance) return false;
  return true;
}

Eigen::VectorXd GraspLikelihood::start(const Eigen::VectorXd& configuration) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(dimension());
  x.tail(dofs_) = context_.hand->clamp(configuration);
  return x;
}

Pose GraspLikelihood::world_T_wrist(const Eigen::VectorXd& x) const {
  const Eigen::Matrix<double, 6, 1> xi = x.head<6>();
  return pose_exp_about(world_T_reference_, xi);
}

Eigen::VectorXd GraspLikelihood::configuration(const Eigen::VectorXd& x) const { return x.tail(dofs_); }

WarpedTrajectory GraspLikelihood::warped(const Eigen::VectorXd& x) const {
  return warp_trajectory(*context_.hand, *trajectory_, world_T_wrist(x), context_.hand->clamp(configuration(x)));
}

template <typename T>
T GraspLikelihood::differentiable_cost(const T* x, T* config, T* per_link) const {
  // Wrist about the reference (core/pose.hpp), then every link (Eq. 21's k_i^for).
  Eigen::Matrix<T, 6, 1> xi;
  for (int i = 0; i < 6; ++i) xi[i] = x[i];
  const PoseT<T> world_T_wrist = pose_exp_about(world_T_reference_.template cast<T>(), xi);
  const T* q = x + 6;
  const Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, 1>> hc(q, dofs_);
  const T c = -context_.configuration_model->log_pdf(hc);  // Eq. 17
  thread_local std::vector<PoseT<T>> world_T_link;
  hand::forward_kinematics_t(*context_.hand, world_T_wrist, q, world_T_link);
  const std::vector<QueryDensity>& queries = *context_.queries;
  T query(0.0);
  if constexpr (std::is_same_v<T, double>) {
    // Every link's kernels requested before the first is summed: their misses overlap.
    thread_local std::vector<const Pose*> poses;
    thread_local std::vector<double> values;
    poses.resize(queries.size());
    values.resize(queries.size());
    for (std::size_t i = 0; i < queries.size(); ++i) poses[i] = &world_T_link[static_cast<std::size_t>(queries[i].link())];
    QueryDensity::log_pdf_each(queries, poses.data(), values.data());  // Eq. 18, 21
    for (std::size_t i = 0; i < queries.size(); ++i) {
      if (per_link) per_link[i] = -values[i];
      query -= values[i];
    }
    if (config) *config = c;
    return c + query;
  }
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const PoseT<T>& s = world_T_link[static_cast<std::size_t>(queries[i].link())];
    const T term = -query_log_pdf(queries[i], s);  // Eq. 18, 21
    if (per_link) per_link[i] = term;
    query += term;
  }
  if (config) *config = c;
  return c + query;
}

double GraspLikelihood::collision(const Eigen::VectorXd& x, std::vector<double>* depths) const {
  return collision(x, depths, nullptr);
}

bool GraspLikelihood::sweeps_warped_trajectory() const {
  return context_.object_points != nullptr && options_.collision_waypoints == 0;
}

double GraspLikelihood::collision(const Eigen::VectorXd& x, std::vector<double>* depths, WaypointSweep* sweep) const {
  if (depths) depths->clear();
  if (sweep) sweep->clear();
  if (!inside(x)) return kInf;
  if (!context_.object_points) return 0.0;
  try {
    const hand::HandModel& hand = *context_.hand;
    const Pose world_T_candidate = world_T_wrist(x);
    const Eigen::VectorXd hc = configuration(x);
    hand::HandData data(hand);
    Eigen::VectorXd q(dofs_);
    double w = 0.0;
    for (const auto& [k, omega] : collision_waypoints_) {  // ω rising to 1 at the final
      warped_configuration(hand, *trajectory_, k, hc, q);
      hand::forward_kinematics(hand, data, world_T_candidate * trajectory_->final_T_wrist[k], q);
      const double d = hand::max_penetration(hand, data, *context_.object_points).depth;
      if (depths) depths->push_back(d);
      if (sweep) {  // max_penetration has posed the shapes (data.aabb_min)
        sweep->waypoint.push_back(k);
        sweep->lowest_z.push_back(data.aabb_min.z());
        sweep->wrist.push_back(data.world_T_wrist.position);
        if (data.aabb_min.z() < sweep->stop_below_z) {
          sweep->stopped = true;
          return kInf;
        }
      }
      w += omega * std::expm1(options_.collision_alpha * d);  // Eq. 22's W, as −log W
    }
    return std::isfinite(w) ? w : kInf;
  } catch (...) {
    return kInf;
  }
}

LikelihoodTerms GraspLikelihood::terms(const Eigen::VectorXd& x) const {
  LikelihoodTerms t;
  t.query_weight = context_.query_weight;
  const std::size_t nq = context_.queries->size();
  t.per_link.assign(nq, kInf);
  if (!inside(x)) {
    t.config = t.query = t.collision = kInf;
    return t;
  }
  try {
    double config = kInf;
    const double v = differentiable_cost(x.data(), &config, t.per_link.data());
    t.config = std::isnan(config) ? kInf : config;
    t.query = std::isnan(v) ? kInf : v - config;
    if (!std::isfinite(v)) t.query = kInf;
    for (double& p : t.per_link)
      if (std::isnan(p)) p = kInf;
  } catch (...) {
    t.config = t.query = kInf;
  }
  t.collision = collision(x, &t.penetration);
  return t;
}

double GraspLikelihood::cost(const Eigen::VectorXd& x) const {
  if (!inside(x)) return kInf;
  try {
    double config = 0.0;
    const double v = differentiable_cost(x.data(), &config, static_cast<double*>(nullptr));
    if (!std::isfinite(v) || std::isnan(config)) return kInf;
    switch (options_.objective) {
      case Objective::kEq21: return v;
      case Objective::kEq22: return v + collision(x);
      case Objective::kEq24: return collision(x) + config + context_.query_weight * (v - config);
    }
  } catch (...) {
  }
  return kInf;
}

double GraspLikelihood::normalised_cost(const Eigen::VectorXd& x) const {
  if (!inside(x)) return kInf;
  try {
    double config = 0.0;
    const double v = differentiable_cost(x.data(), &config, static_cast<double*>(nullptr));
    if (!std::isfinite(v) || std::isnan(config)) return kInf;
    const double c = collision(x) + config + context_.query_weight * (v - config);  // Eq. 24
    return std::isnan(c) ? kInf : c;
  } catch (...) {
    return kInf;
  }
}

double GraspLikelihood::normalised_cost_given_eq21_and_collision(const Eigen::VectorXd& x, double eq21,
                                                                  double collision) const {
  if (!inside(x) || !std::isfinite(eq21) || std::isnan(collision)) return kInf;
  try {
    const double config = -context_.configuration_model->log_pdf(configuration(x));  // Eq. 17
    if (!std::isfinite(config)) return kInf;
    const double w = context_.query_weight;
    const double c = collision + w * eq21 - (w - 1.0) * config;  // Eq. 24
    return std::isnan(c) ? kInf : c;
  } catch (...) {
    return kInf;
  }
}

double GraspLikelihood::normalised_cost_given_eq21(const Eigen::VectorXd& x, double eq21) const {
  if (!inside(x) || !std::isfinite(eq21)) return kInf;
  return normalised_cost_given_eq21_and_collision(x, eq21, collision(x));
}

double GraspLikelihood::eq21_and_gradient(const Eigen::VectorXd& x, double* config, Eigen::VectorXd& g_total,
                                          Eigen::VectorXd& g_config) const {
  // Forward kinematics in double, each query density's value and gradient with respect to its
  // link's pose (p, q ∈ R^4), and the chain rule by rigid-body motion: a world rotation δφ
  // about point c moves link i by δφ × (p_i − c) and turns it by δφ, so with the force
  // F_i = ∂L/∂p_i and the moment τ_i = ½(w g_u − g_w u + u × g_u) of g = ∂L/∂q_i (q_i = (w, u)),
  // ∂L/∂θ_j = a_j·(M_j − o_j × F_j) for a revolute joint (axis a_j through o_j, F_j and
  // M_j = Σ p_i × F_i + τ_i summed over the links it moves), a_j·F_j for a prismatic one; the
  // wrist's translation is R_ref·t and its rotation R_ref·Exp(ω), about the wrist's origin.
  const hand::HandModel& hand = *context_.hand;
  const int n = dimension();
  g_total.setZero(n);
  g_config.setZero(n);
  const Eigen::Matrix<double, 6, 1> xi = x.head<6>();
  const Pose world_T_wrist = pose_exp_about(world_T_reference_, xi);
  thread_local std::vector<Pose> world_T_link;
  hand::forward_kinematics_t(hand, world_T_wrist, x.data() + 6, world_T_link);
  const Eigen::Map<const Eigen::VectorXd> hc(x.data() + 6, dofs_);
  const double c = config_and_gradient(*context_.configuration_model, hc, g_config.tail(dofs_));  // Eq. 17
  *config = c;
  const std::size_t links = world_T_link.size();
  thread_local std::vector<Eigen::Vector3d> force, moment;
  force.assign(links, Eigen::Vector3d::Zero());
  moment.assign(links, Eigen::Vector3d::Zero());
  double query = 0.0;
  const std::vector<QueryDensity>& queries = *context_.queries;
  thread_local std::vector<const Pose*> poses;
  thread_local std::vector<double> values;
  thread_local std::vector<Eigen::Matrix<double, 7, 1>> gradients;
  poses.resize(queries.size());
  values.resize(queries.size());
  gradients.resize(queries.size());
  for (std::size_t i = 0; i < queries.size(); ++i) poses[i] = &world_T_link[static_cast<std::size_t>(queries[i].link())];
  QueryDensity::log_pdf_gradient_each(queries, poses.data(), values.data(), gradients.data());  // Eq. 18
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const QueryDensity& density = queries[i];
    const Pose& s = *poses[i];
    const Eigen::Matrix<double, 7, 1>& g = gradients[i];
    const double v = values[i];
    if (!std::isfinite(v)) return kInf;
    query -= v;
    const Eigen::Vector3d f = -g.head<3>();  // of −log Q
    const Eigen::Vector3d gu = -g.segment<3>(3), u = s.rotation.vec();
    const double gw = -g[6], w = s.rotation.w();
    const Eigen::Vector3d tau = 0.5 * (w * gu - gw * u + u.cross(gu));
    force[static_cast<std::size_t>(density.link())] += f;
    moment[static_cast<std::size_t>(density.link())] += s.position.cross(f) + tau;
  }
  // Joints in reverse topological order: each adds its child's subtree to its parent's.
  const auto& joints = hand.joints();
  for (std::size_t j = joints.size(); j-- > 0;) {
    const hand::Joint& joint = joints[j];
    const std::size_t child = j + 1, parent = static_cast<std::size_t>(joint.parent_link);
    if (joint.dof >= 0) {
      const Pose& frame = world_T_link[child];  // the joint's frame (the child's origin)
      const Eigen::Vector3d axis = frame.rotation * joint.axis;
      double d = 0.0;
      if (joint.type == hand::JointType::kRevolute) d = axis.dot(moment[child] - frame.position.cross(force[child]));
      if (joint.type == hand::JointType::kPrismatic) d = axis.dot(force[child]);
      g_total[6 + joint.dof] += joint.multiplier * d;
    }
    force[parent] += force[child];
    moment[parent] += moment[child];
  }
  const Eigen::Matrix3d reference_R = world_T_reference_.rotation.toRotationMatrix();
  const Eigen::Matrix3d wrist_R = world_T_wrist.rotation.toRotationMatrix();
  g_total.head<3>() = reference_R.transpose() * force[0];
  g_total.segment<3>(3) = right_jacobian(x.segment<3>(3)).transpose() * wrist_R.transpose() *
                          (moment[0] - world_T_wrist.position.cross(force[0]));
  g_total += g_config;
  return c + query;
}

double GraspLikelihood::cost_and_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) const {
  return objective_and_gradient(x, gradient, false);
}

double GraspLikelihood::cost_and_gradient_reference(const Eigen::VectorXd& x, Eigen::VectorXd& gradient) const {
  return objective_and_gradient(x, gradient, true);
}

double GraspLikelihood::objective_and_gradient(const Eigen::VectorXd& x, Eigen::VectorXd& gradient,
                                               bool reference) const {
  const int n = dimension();
  gradient.setZero(n);
  if (!inside(x)) return kInf;
  try {
    Eigen::VectorXd g_total(n), g_config(n);
    double config = 0.0;
    const double v = !reference ? eq21_and_gradient(x, &config, g_total, g_config)
                     : n == 25  ? jet_gradient<25>(*this, x, &config, g_total, g_config)
                                : jet_gradient<8>(*this, x, &config, g_total, g_config);
    if (!std::isfinite(v) || !g_total.allFinite() || !g_config.allFinite()) {
      gradient.setZero(n);
      return kInf;
    }
    double value = v;
    if (options_.objective == Objective::kEq21) {
      gradient = g_total;
    } else {
      const double wq = options_.objective == Objective::kEq24 ? context_.query_weight : 1.0;
      // config + wq·query = wq·(config + query) − (wq − 1)·config
      gradient = wq * g_total - (wq - 1.0) * g_config;
      value = config + wq * (v - config);
      const double w = collision(x);
      if (!std::isfinite(w)) {
        gradient.setZero(n);
        return kInf;
      }
      value += w;
      // W by central differences, inside the bounds.
      const opt::Bounds b = bounds();
      Eigen::VectorXd xp = x, xm = x;
      for (int i = 0; i < n; ++i) {
        const double hi = std::min(x[i] + kCollisionStep, b.upper[i]);
        const double lo = std::max(x[i] - kCollisionStep, b.lower[i]);
        if (!(hi > lo)) continue;
        xp[i] = hi;
        xm[i] = lo;
        const double wp = collision(xp), wm = collision(xm);
        xp[i] = xm[i] = x[i];
        if (std::isfinite(wp) && std::isfinite(wm)) gradient[i] += (wp - wm) / (hi - lo);
      }
    }
    return value;
  } catch (...) {
    gradient.setZero(n);
    return kInf;
  }
}

// Instantiations: double (hot path) and the Jets of cost_and_gradient.
template double GraspLikelihood::differentiable_cost<double>(const double*, double*, double*) const;
template ceres::Jet<double, 25> GraspLikelihood::differentiable_cost<ceres::Jet<double, 25>>(
    const ceres::Jet<double, 25>*, ceres::Jet<double, 25>*, ceres::Jet<double, 25>*) const;
template ceres::Jet<double, 8> GraspLikelihood::differentiable_cost<ceres::Jet<double, 8>>(
    const ceres::Jet<double, 8>*, ceres::Jet<double, 8>*, ceres::Jet<double, 8>*) const;

// --- GraspProblem ---------------------------------------------------------------------------

GraspProblem::GraspProblem(GraspLikelihood likelihood)
    : likelihood_(std::move(likelihood)), bounds_(likelihood_.bounds()) {}

}  // namespace basin::infer
