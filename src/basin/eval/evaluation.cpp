#include "basin/eval/evaluation.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "basin/core/rng.hpp"
#include "basin/hand/kinematics.hpp"

namespace basin::eval {

namespace {

/// FNV-1a: a stable hash of an object's name, to give each object its own random stream.
std::uint64_t name_hash(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

void EvaluationOptions::validate() const {
  infer.validate();
  trial.validate();
  camera.validate();
  if (placements < 1) throw std::invalid_argument("evaluation: placements must be >= 1, got " + std::to_string(placements));
}

objects::Object place_object(const objects::Object& object, int placement, std::uint64_t seed, double* azimuth_deg,
                             Eigen::Vector2d* shift) {
  objects::Object placed = object;
  double azimuth = 0.0;
  Eigen::Vector2d d = Eigen::Vector2d::Zero();
  if (placement > 0) {
    Rng rng = Rng(seed).split(name_hash(object.name)).split(static_cast<std::uint64_t>(placement)).split(2);
    azimuth = rng.uniform(0.0, 2 * M_PI);
    d = Eigen::Vector2d(rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02));
  }
  placed.table_T_object =
      Pose(Eigen::Vector3d(d.x(), d.y(), 0.0), Eigen::Quaterniond(Eigen::AngleAxisd(azimuth, Eigen::Vector3d::UnitZ()))) *
      object.table_T_object;
  if (azimuth_deg) *azimuth_deg = azimuth * 180.0 / M_PI;
  if (shift) *shift = d;
  return placed;
}

sim::Grasp random_grasp(const hand::HandModel& hand, const cloud::PointCloud& cloud, Rng& rng) {
  if (cloud.points.empty()) throw std::invalid_argument("random grasp: empty cloud");
  Eigen::Vector3d lo = cloud.points[0], hi = cloud.points[0];
  for (const Eigen::Vector3d& p : cloud.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  Eigen::Vector3d d;  // from the object towards the hand: a direction of the upper half-space
  do {
    d = Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal());
  } while (d.norm() < 1e-9 || d.z() / d.norm() < 0.2);
  d.normalize();
  // Palm +x (the palm's normal, towards which the fingers curl) points at the object: −d.
  const Eigen::Vector3d x = -d;
  Eigen::Vector3d helper = std::abs(x.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  Eigen::Vector3d y = helper.cross(x).normalized();
  const double roll = rng.uniform(-M_PI, M_PI);
  y = Eigen::AngleAxisd(roll, x) * y;
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = x.cross(y);
  const Eigen::Quaterniond q(r);
  const Pose wrist_T_palm =
      hand.palm_link() >= 0 ? hand::wrist_T_link(hand, hand.palm_link(), Eigen::VectorXd::Zero(hand.num_dofs())) : Pose();
  const double distance = rng.uniform(0.08, 0.12);
  auto wrist_for_palm_at = [&](const Eigen::Vector3d& palm_position) {
    const Pose world_T_palm(palm_position, q);
    return world_T_palm * wrist_T_palm.inverse();
  };
  sim::Grasp g;
  g.type = "random";
  g.wrist_trajectory.push_back({0.0, wrist_for_palm_at(centre + (distance + 0.10) * d)});
  g.wrist_trajectory.push_back({1.5, wrist_for_palm_at(centre + distance * d)});
  g.motor.push_back({0.0, 0.0});
  g.motor.push_back({0.75, 0.0});
  g.motor.push_back({1.5, 0.5});
  return g;
}

TrialRecord run_placement(const learn::GraspModels& models, const hand::HandModel& hand, const objects::Object& object,
                          int placement, const EvaluationOptions& options, const Progress& progress) {
  TrialRecord rec;
  rec.object = object.name;
  rec.placement = placement;
  Eigen::Vector2d shift;
  const objects::Object placed = place_object(object, placement, options.seed, &rec.azimuth_deg, &shift);
  rec.shift_x_m = shift.x();
  rec.shift_y_m = shift.y();
  const cloud::CameraParams camera = objects::camera_looking_at(placed, options.camera);
  const Rng stream = Rng(options.seed).split(name_hash(object.name)).split(static_cast<std::uint64_t>(placement));
  Rng sense_rng = stream.split(0), plan_rng = stream.split(1);
  const cloud::SensedCloud sensed = cloud::sense(objects::world_mesh(placed), camera, sense_rng);
  rec.coverage = sensed.coverage;
  rec.cloud_points = sensed.cloud.points.size();

  const auto t0 = std::chrono::steady_clock::now();
  sim::Grasp grasp;
  try {
    if (options.planner == Planner::kRandom) {
      grasp = random_grasp(hand, sensed.cloud, plan_rng);
      rec.grasp_type = "random";
    } else {
      const infer::InferResult result = infer::infer(models, sensed.cloud, hand, options.infer, plan_rng, progress);
      if (result.grasps.empty()) {
        rec.reason = "no reachable grasp found";
        rec.infer_s = seconds_since(t0);
        return rec;
      }
      rec.grasps = result.grasps.size();
      grasp = infer::to_grasp_plan(result, hand, object.name).grasps.front();
      rec.grasp_type = result.grasps.front().type;
      rec.example = result.grasps.front().example_id;
      rec.likelihood = result.grasps.front().likelihood();
    }
  } catch (const std::invalid_argument& e) {
    rec.reason = std::string("planning failed: ") + e.what();
    rec.infer_s = seconds_since(t0);
    return rec;
  }
  rec.infer_s = seconds_since(t0);

  const auto t1 = std::chrono::steady_clock::now();
  sim::TrialOptions trial = options.trial;
  trial.record_interval = 0.0;
  const sim::TrialResult verdict = sim::run_trial(hand, placed, grasp, trial);
  rec.trial_s = seconds_since(t1);
  rec.success_lift = verdict.success_lift;
  rec.success_strict = verdict.success_strict;
  rec.displacement_m = verdict.displacement_m;
  rec.rotation_deg = verdict.rotation_deg;
  rec.reason = verdict.reason;
  return rec;
}

std::vector<TrialRecord> evaluate(const learn::GraspModels& models, const hand::HandModel& hand,
                                  const std::vector<objects::Object>& objects, const EvaluationOptions& options,
                                  const Progress& progress) {
  options.validate();
  std::vector<TrialRecord> out;
  const int total = static_cast<int>(objects.size()) * options.placements;
  for (const objects::Object& object : objects)
    for (int k = 0; k < options.placements; ++k) {
      TrialRecord r = run_placement(models, hand, object, k, options, progress);
      if (progress) {
        char line[256];
        std::snprintf(line, sizeof line, "[%d/%d] %s placement %d: %s, lift %s, strict %s (infer %.1f s, trial %.1f s)",
                      static_cast<int>(out.size()) + 1, total, r.object.c_str(), k,
                      r.grasp_type.empty() ? "no grasp" : r.grasp_type.c_str(), r.success_lift ? "yes" : "no",
                      r.success_strict ? "yes" : "no", r.infer_s, r.trial_s);
        progress(line);
      }
      out.push_back(std::move(r));
    }
  return out;
}

std::string records_csv(const std::vector<TrialRecord>& records) {
  auto num = [](double x) -> std::string {
    if (!std::isfinite(x)) return "";
    char b[64];
    std::snprintf(b, sizeof b, "%.6g", x);
    return b;
  };
  auto field = [](const std::string& t) {
    if (t.find_first_of(",\"\n") == std::string::npos) return t;
    std::string q = "\"";
    for (char c : t) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  std::ostringstream s;
  s << "object,placement,azimuth_deg,shift_x_m,shift_y_m,coverage,cloud_points,grasps,grasp_type,example,likelihood,"
       "success_lift,success_strict,displacement_m,rotation_deg,reason,infer_s,trial_s\n";
  for (const TrialRecord& r : records)
    s << field(r.object) << ',' << r.placement << ',' << num(r.azimuth_deg) << ',' << num(r.shift_x_m) << ','
      << num(r.shift_y_m) << ',' << num(r.coverage) << ',' << r.cloud_points << ',' << r.grasps << ',' << r.grasp_type
      << ',' << (r.example >= 0 ? std::to_string(r.example) : "") << ',' << (r.grasp_type.empty() ? "" : num(r.likelihood))
      << ',' << (r.success_lift ? 1 : 0) << ',' << (r.success_strict ? 1 : 0) << ',' << num(r.displacement_m) << ','
      << num(r.rotation_deg) << ',' << field(r.reason) << ',' << num(r.infer_s) << ',' << num(r.trial_s) << '\n';
  return s.str();
}

Rate wilson(int successes, int trials, double z) {
  Rate r;
  r.successes = successes;
  r.trials = trials;
  if (trials <= 0) return r;
  const double n = trials, p = successes / n, z2 = z * z;
  r.rate = p;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n);
  r.low = std::max(0.0, centre - half);
  r.high = std::min(1.0, centre + half);
  return r;
}

Rate lift_rate(const std::vector<TrialRecord>& records) {
  int s = 0;
  for (const TrialRecord& r : records) s += r.success_lift ? 1 : 0;
  return wilson(s, static_cast<int>(records.size()));
}

Rate strict_rate(const std::vector<TrialRecord>& records) {
  int s = 0;
  for (const TrialRecord& r : records) s += r.success_strict ? 1 : 0;
  return wilson(s, static_cast<int>(records.size()));
}

learn::GraspModels single_trajectory(const learn::GraspModels& models) {
  learn::GraspModels m = models;
  for (learn::TypeModel& t : m.types)
    for (learn::ExampleModel& e : t.examples)
      if (e.trajectories.size() > 1) e.trajectories.resize(1);
  return m;
}

learn::GraspModels single_example(const learn::GraspModels& models) {
  learn::GraspModels m = models;
  for (learn::TypeModel& t : m.types)
    if (t.examples.size() > 1) t.examples.erase(t.examples.begin() + 1, t.examples.end());
  return m;
}

}  // namespace basin::eval
