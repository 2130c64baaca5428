#include "basin/optimizers/ceres_optimizer.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include <ceres/ceres.h>
#include <ceres/manifold.h>
#include <ceres/product_manifold.h>

namespace basin::opt {

void CeresOptions::validate() const {
  if (max_iterations < 1) throw std::invalid_argument("ceres: max_iterations must be >= 1, got " + std::to_string(max_iterations));
  if (lbfgs_rank < 1) throw std::invalid_argument("ceres: lbfgs_rank must be >= 1, got " + std::to_string(lbfgs_rank));
  if (!(function_tolerance >= 0) || !(gradient_tolerance >= 0) || !(parameter_tolerance >= 0))
    throw std::invalid_argument("ceres: tolerances must be >= 0");
  if (!(max_time_s >= 0)) throw std::invalid_argument("ceres: max_time_s must be >= 0");
  if (rotation_offset < -1) throw std::invalid_argument("ceres: rotation_offset must be >= -1, got " + std::to_string(rotation_offset));
}

namespace {

/// x(y) and dx/dy for one variable with bounds [l, u] (see the header).
struct BoundMap {
  double l, u;
  void to_x(double y, double& x, double& dxdy) const {
    const bool fl = std::isfinite(l), fu = std::isfinite(u);
    if (fl && fu) {
      const double m = 0.5 * (l + u), r = 0.5 * (u - l);
      x = m + r * std::sin(y);
      dxdy = r * std::cos(y);
    } else if (fl) {
      const double s = std::sqrt(1.0 + y * y);
      x = l + (s - 1.0);
      dxdy = y / s;
    } else if (fu) {
      const double s = std::sqrt(1.0 + y * y);
      x = u - (s - 1.0);
      dxdy = -y / s;
    } else {
      x = y;
      dxdy = 1.0;
    }
  }
  double to_y(double x) const {
    const bool fl = std::isfinite(l), fu = std::isfinite(u);
    if (fl && fu) {
      const double m = 0.5 * (l + u), r = 0.5 * (u - l);
      if (r == 0) return 0.0;
      // Start strictly inside: at the bound the derivative r cos(y) vanishes.
      const double s = std::max(-1.0 + 1e-9, std::min(1.0 - 1e-9, (x - m) / r));
      return std::asin(s);
    }
    if (fl) {
      const double d = std::max(x - l, 1e-9) + 1.0;
      return std::sqrt(d * d - 1.0);
    }
    if (fu) {
      const double d = std::max(u - x, 1e-9) + 1.0;
      return std::sqrt(d * d - 1.0);
    }
    return x;
  }
};

/// ω = log(q/|q|) for q in Eigen's memory order (x, y, z, w), the shorter of ±q; for any
/// scalar (double, ceres::Jet).
template <typename T>
Eigen::Matrix<T, 3, 1> rotation_vector_of(const T* q) {
  using std::atan2;
  using std::sqrt;
  const T norm = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  T x = q[0] / norm, y = q[1] / norm, z = q[2] / norm, w = q[3] / norm;
  if (w < T(0)) {
    x = -x;
    y = -y;
    z = -z;
    w = -w;
  }
  const T s2 = x * x + y * y + z * z;
  T k;
  if (s2 < T(1e-16)) {
    k = T(2) / w * (T(1) - s2 / (T(3) * w * w));  // 2 atan2(s, w)/s, Taylor in s
  } else {
    const T s = sqrt(s2);
    k = T(2) * atan2(s, w) / s;
  }
  return Eigen::Matrix<T, 3, 1>(k * x, k * y, k * z);
}

using Manifold3 = ceres::ProductManifold<ceres::EuclideanManifold<ceres::DYNAMIC>, ceres::EigenQuaternionManifold,
                                         ceres::EuclideanManifold<ceres::DYNAMIC>>;

std::unique_ptr<Manifold3> make_manifold(int n, int offset) {
  return std::make_unique<Manifold3>(ceres::EuclideanManifold<ceres::DYNAMIC>(offset), ceres::EigenQuaternionManifold(),
                                     ceres::EuclideanManifold<ceres::DYNAMIC>(n - offset - 3));
}

class Function final : public ceres::FirstOrderFunction {
 public:
  Function(const CeresObjective& objective, EvaluationCounter& counter) : objective_(objective), counter_(counter) {}
  int NumParameters() const override { return objective_.ambient_size(); }
  bool Evaluate(const double* z, double* cost, double* gradient) const override {
    const Eigen::Map<const Eigen::VectorXd> zv(z, NumParameters());
    if (gradient == nullptr) {
      if (counter_.exhausted()) return false;
      *cost = counter_.value(objective_.to_x(zv));
      return std::isfinite(*cost);
    }
    Eigen::VectorXd g;
    double f;
    if (!objective_.evaluate(zv, f, g, &counter_)) return false;
    *cost = f;
    Eigen::Map<Eigen::VectorXd>(gradient, NumParameters()) = g;
    return true;
  }

 private:
  const CeresObjective& objective_;
  EvaluationCounter& counter_;
};

class Callback final : public ceres::IterationCallback {
 public:
  Callback(EvaluationCounter& counter, Result& result) : counter_(counter), result_(result) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    result_.trace.push_back({s.iteration, counter_.evaluations(), counter_.best_value(), s.cost, s.gradient_max_norm,
                             counter_.elapsed()});
    if (counter_.exhausted()) {
      stopped_for_budget_ = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }
  bool stopped_for_budget() const { return stopped_for_budget_; }

 private:
  EvaluationCounter& counter_;
  Result& result_;
  bool stopped_for_budget_ = false;
};

}  // namespace

CeresObjective::CeresObjective(const Problem& problem, int rotation_offset)
    : problem_(problem), n_(problem.dimension()), offset_(rotation_offset), bounds_(problem.bounds()) {
  if (rotation_offset < -1 || rotation_offset > n_ - 3)
    throw std::invalid_argument("ceres: rotation_offset " + std::to_string(rotation_offset) + " outside -1.." +
                                std::to_string(n_ - 3) + " for dimension " + std::to_string(n_));
  if (!problem.has_gradient()) throw std::invalid_argument("ceres: problem '" + problem.name() + "' has no gradient");
}

Eigen::VectorXd CeresObjective::to_parameters(const Eigen::VectorXd& x) const {
  if (x.size() != n_) throw std::invalid_argument("ceres: x has size " + std::to_string(x.size()) + ", problem dimension " + std::to_string(n_));
  const Eigen::VectorXd xc = bounds_.clamp(x);
  Eigen::VectorXd z(ambient_size());
  int j = 0;
  for (int i = 0; i < n_; ++i) {
    if (i == offset_) {
      const Eigen::Vector3d w = xc.segment<3>(i);
      const double angle = w.norm();
      const Eigen::Quaterniond q = angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, w / angle)) : Eigen::Quaterniond::Identity();
      z.segment<4>(j) = q.coeffs();  // x, y, z, w
      j += 4;
      i += 2;
      continue;
    }
    z[j++] = BoundMap{bounds_.lower[i], bounds_.upper[i]}.to_y(xc[i]);
  }
  return z;
}

Eigen::VectorXd CeresObjective::to_x(const Eigen::VectorXd& z) const {
  Eigen::VectorXd x(n_);
  int j = 0;
  double d;
  for (int i = 0; i < n_; ++i) {
    if (i == offset_) {
      x.segment<3>(i) = rotation_vector_of(z.data() + j);
      j += 4;
      i += 2;
      continue;
    }
    BoundMap{bounds_.lower[i], bounds_.upper[i]}.to_x(z[j++], x[i], d);
  }
  return x;
}

bool CeresObjective::evaluate(const Eigen::VectorXd& z, double& f, Eigen::VectorXd& gradient, EvaluationCounter* counter) const {
  if (z.size() != ambient_size())
    throw std::invalid_argument("ceres: parameters of size " + std::to_string(z.size()) + ", expected " + std::to_string(ambient_size()));
  Eigen::VectorXd x(n_), dxdy(n_);
  Eigen::Matrix<double, 3, 4> dw_dq = Eigen::Matrix<double, 3, 4>::Zero();
  int j = 0;
  for (int i = 0; i < n_; ++i) {
    if (i == offset_) {
      using J = ceres::Jet<double, 4>;
      J q[4];
      for (int a = 0; a < 4; ++a) q[a] = J(z[j + a], a);
      const Eigen::Matrix<J, 3, 1> w = rotation_vector_of(q);
      for (int r = 0; r < 3; ++r) {
        x[i + r] = w[r].a;
        dw_dq.row(r) = w[r].v.transpose();
      }
      j += 4;
      i += 2;
      continue;
    }
    BoundMap{bounds_.lower[i], bounds_.upper[i]}.to_x(z[j++], x[i], dxdy[i]);
  }
  Eigen::VectorXd g(n_);
  bool ok;
  if (counter) {
    ok = counter->value_and_gradient(x, f, g);
  } else {
    f = problem_.value_and_gradient(x, g);
    ok = std::isfinite(f) && g.allFinite();
  }
  gradient.setZero(ambient_size());
  if (!ok) return false;
  j = 0;
  for (int i = 0; i < n_; ++i) {
    if (i == offset_) {
      gradient.segment<4>(j) = dw_dq.transpose() * g.segment<3>(i);
      j += 4;
      i += 2;
      continue;
    }
    gradient[j++] = g[i] * dxdy[i];
  }
  return gradient.allFinite();
}

Eigen::VectorXd CeresObjective::plus(const Eigen::VectorXd& z, const Eigen::VectorXd& delta) const {
  if (z.size() != ambient_size() || delta.size() != tangent_size()) throw std::invalid_argument("ceres: plus: wrong sizes");
  if (offset_ < 0) return z + delta;
  Eigen::VectorXd out(ambient_size());
  make_manifold(n_, offset_)->Plus(z.data(), delta.data(), out.data());
  return out;
}

Eigen::VectorXd CeresObjective::tangent_gradient(const Eigen::VectorXd& z, const Eigen::VectorXd& ambient_gradient) const {
  if (z.size() != ambient_size() || ambient_gradient.size() != ambient_size()) throw std::invalid_argument("ceres: tangent_gradient: wrong sizes");
  if (offset_ < 0) return ambient_gradient;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> jacobian(ambient_size(), tangent_size());
  make_manifold(n_, offset_)->PlusJacobian(z.data(), jacobian.data());
  return jacobian.transpose() * ambient_gradient;
}

Result minimize_ceres(const Problem& problem, const Eigen::VectorXd& x0, const CeresOptions& options) {
  options.validate();
  const int n = problem.dimension();
  if (x0.size() != n) throw std::invalid_argument("ceres: x0 has size " + std::to_string(x0.size()) + ", problem dimension " + std::to_string(n));
  if (!problem.has_gradient()) throw std::invalid_argument("ceres: problem '" + problem.name() + "' has no gradient");
  const CeresObjective objective(problem, options.rotation_offset);
  Eigen::VectorXd z = objective.to_parameters(x0);

  Result res;
  res.optimizer = "ceres";
  EvaluationCounter counter(problem, options.max_evaluations);
  const Eigen::VectorXd x_start = objective.to_x(z);
  auto* function = new Function(objective, counter);  // owned by the GradientProblem
  std::unique_ptr<ceres::GradientProblem> gradient_problem;
  if (options.rotation_offset >= 0) {
    gradient_problem = std::make_unique<ceres::GradientProblem>(function, make_manifold(n, options.rotation_offset).release());
  } else {
    gradient_problem = std::make_unique<ceres::GradientProblem>(function);
  }
  Callback callback(counter, res);

  ceres::GradientProblemSolver::Options solver_options;
  solver_options.line_search_direction_type = ceres::LBFGS;
  solver_options.max_lbfgs_rank = options.lbfgs_rank;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.gradient_tolerance = options.gradient_tolerance;
  solver_options.parameter_tolerance = options.parameter_tolerance;
  if (options.max_time_s > 0) solver_options.max_solver_time_in_seconds = options.max_time_s;
  solver_options.logging_type = ceres::SILENT;
  solver_options.callbacks.push_back(&callback);

  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(solver_options, *gradient_problem, z.data(), &summary);

  switch (summary.termination_type) {
    case ceres::CONVERGENCE: res.termination = Termination::kConverged; break;
    case ceres::NO_CONVERGENCE:
      res.termination = counter.exhausted() ? Termination::kBudgetExhausted
                        : summary.iterations.size() > static_cast<std::size_t>(options.max_iterations) ? Termination::kMaxIterations
                        : (options.max_time_s > 0 && summary.total_time_in_seconds >= options.max_time_s) ? Termination::kTimeLimit
                                                                                                             : Termination::kMaxIterations;
      break;
    case ceres::USER_SUCCESS: res.termination = Termination::kBudgetExhausted; break;
    default: res.termination = counter.exhausted() ? Termination::kBudgetExhausted : Termination::kNoProgress; break;
  }
  res.message = summary.message;
  res.initial_cost = summary.initial_cost;  // Ceres' own (charged) evaluation of the start
  res.x = counter.best_x().size() ? counter.best_x() : x_start;
  res.final_cost = counter.best_value();
  res.evaluations = counter.evaluations();
  res.gradient_evaluations = counter.gradient_evaluations();
  res.wall_s = counter.elapsed();
  return res;
}

}  // namespace basin::opt
