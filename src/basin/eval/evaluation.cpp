#include "basin/eval/evaluation.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>

#include <nlohmann/json.hpp>

#include "basin/core/io.hpp"
#include "basin/core/rng.hpp"
#include "basin/hand/kinematics.hpp"
#include "basin/hand/synergy.hpp"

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
  infer::matched_to_motor(infer, motor_profile, reach_alpha).validate();  // the options inference will run with
  trial.validate();
  camera.validate();
  if (placements < 1) throw std::invalid_argument("evaluation: placements must be >= 1, got " + std::to_string(placements));
  if (jobs < 1) throw std::invalid_argument("evaluation: jobs must be >= 1, got " + std::to_string(jobs));
  if (!plans_out.empty() && !replay_plans.empty())
    throw std::invalid_argument("evaluation: plans_out and replay_plans are both set (a replay keeps no plans: its "
                                "plans are in '" + replay_plans + "')");
  if (!(wrist_error_m >= 0) || !std::isfinite(wrist_error_m) || !(wrist_error_rad >= 0) || !std::isfinite(wrist_error_rad))
    throw std::invalid_argument("evaluation: wrist_error_m and wrist_error_rad must be finite and >= 0, got " +
                                std::to_string(wrist_error_m) + " and " + std::to_string(wrist_error_rad));
  if (verify_top < 0) throw std::invalid_argument("evaluation: verify_top must be >= 0, got " + std::to_string(verify_top));
  proxy.validate();
  verify.validate();
  if (verify_per_type < 0)
    throw std::invalid_argument("evaluation: verify_per_type must be >= 0, got " + std::to_string(verify_per_type));
  if (audit_top < 0) throw std::invalid_argument("evaluation: audit_top must be >= 0, got " + std::to_string(audit_top));
  if (audit_top > 0 && !replay_plans.empty())
    throw std::invalid_argument("evaluation: audit_top with replay_plans (a replay keeps only the executed plan of '" +
                                replay_plans + "', not the ranked ones)");
  if (audit_top > 0 && planner == Planner::kRandom)
    throw std::invalid_argument("evaluation: audit_top with the random planner (it ranks no grasps)");
  if (!(refine_offset_m >= 0) || !std::isfinite(refine_offset_m))
    throw std::invalid_argument("evaluation: refine_offset_m must be finite and >= 0, got " + std::to_string(refine_offset_m));
  if (!(refine_turn_rad >= 0) || !(refine_turn_rad < static_cast<double>(EIGEN_PI)))
    throw std::invalid_argument("evaluation: refine_turn_rad must be finite and in [0, pi), got " + std::to_string(refine_turn_rad));
  if (refine_turn_rad > 0 && !(refine_offset_m > 0))
    throw std::invalid_argument("evaluation: refine_turn_rad without refine_offset_m (the turns extend the refinement's moves)");
  refine.validate();
  if (refine_offset_m > 0 && planner == Planner::kRandom)
    throw std::invalid_argument("evaluation: refine_offset_m with the random planner (it plans no grasps to refine)");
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

void ProxyCheck::validate() const {
  if (errors < 0) throw std::invalid_argument("verification: errors must be >= 0, got " + std::to_string(errors));
  if (!(error_m >= 0) || !std::isfinite(error_m) || !(error_rad >= 0) || !std::isfinite(error_rad))
    throw std::invalid_argument("verification: error_m and error_rad must be finite and >= 0, got " + std::to_string(error_m) +
                                " and " + std::to_string(error_rad));
  if (!(margin >= 0 && margin <= 1))
    throw std::invalid_argument("verification: margin must be in [0, 1], got " + std::to_string(margin));
  if (!(light >= 0 && light <= 1))
    throw std::invalid_argument("verification: light must be in [0, 1], got " + std::to_string(light));
}

double lift_margin(const sim::TrialResult& result, const sim::TrialOptions& trial) {
  if (!result.success_lift) return std::numeric_limits<double>::infinity();
  return std::max(result.displacement_m / trial.max_displacement, result.rotation_deg / trial.max_rotation_deg);
}

ProxyChoice choose_by_trials(std::size_t k, int per_grasp, double margin,
                             const std::function<ProxyTrial(std::size_t, int)>& run) {
  ProxyChoice choice;
  auto done = [&] { return choice.score == per_grasp && (margin <= 0 || choice.margin < margin); };
  for (std::size_t i = 0; i < k && !done(); ++i) {
    int score = 0;
    double worst = 0.0;
    bool out = false;  // this grasp can no longer be chosen: its last trials are skipped
    for (int j = 0; j < per_grasp && !out; ++j) {
      const ProxyTrial t = run(i, j);
      ++choice.tried;
      if (t.lift) ++score;
      worst = std::max(worst, t.lift ? t.margin : std::numeric_limits<double>::infinity());
      const int most = score + per_grasp - 1 - j;  // its score if every trial left lifts
      // Ties go to the better rank (the best so far) unless a margin breaks them.
      out = j + 1 < per_grasp && choice.score > 0 &&
            (most < choice.score || (most == choice.score && (margin <= 0 || worst >= choice.margin)));
    }
    if (out) continue;
    if (score > choice.score || (margin > 0 && score > 0 && score == choice.score && worst < choice.margin)) {
      choice.index = i;
      choice.score = score;
      choice.margin = worst;
    }
  }
  return choice;
}

ProxyChoice choose_on_proxy(const hand::HandModel& hand, const objects::Object& proxy, const std::vector<sim::Grasp>& grasps,
                            std::size_t k, sim::TrialOptions trial, const ProxyCheck& check, const Rng& errors) {
  check.validate();
  trial.disturbances = false;
  trial.record_interval = 0.0;
  objects::Object light;  // the light copy (check.light > 0): the same shapes, a fraction of the mass
  if (check.light > 0) {
    light = proxy;
    light.mass_kg *= check.light;
    light.inertia *= check.light;
  }
  Rng rng(0);  // grasp i's wrist errors, drawn in order from errors.split(i)
  return choose_by_trials(std::min(k, grasps.size()), check.trials(), check.margin, [&](std::size_t i, int j) {
    if (j == 0) rng = errors.split(static_cast<std::uint64_t>(i));
    const bool on_light = check.light > 0 && j == 1 + check.errors;
    const sim::Grasp g = j == 0 || on_light
                             ? grasps[i]
                             : sim::with_wrist_error(grasps[i], sim::random_wrist_error(check.error_m, check.error_rad, rng));
    const sim::TrialResult r = sim::run_trial(hand, on_light ? light : proxy, g, trial);
    return ProxyTrial{r.success_lift, lift_margin(r, trial)};
  });
}

std::vector<sim::Grasp> refinement_variants(const sim::Grasp& grasp, double offset_m, double turn_rad) {
  grasp.validate();
  if (!(offset_m >= 0) || !std::isfinite(offset_m))
    throw std::invalid_argument("refinement_variants: the offset must be finite and >= 0, got " + std::to_string(offset_m));
  if (!(turn_rad >= 0) || !(turn_rad < static_cast<double>(EIGEN_PI)))
    throw std::invalid_argument("refinement_variants: the turn must be finite and in [0, pi), got " + std::to_string(turn_rad));
  const Eigen::Matrix3d axes = grasp.wrist_trajectory.back().world_T_wrist.rotation.toRotationMatrix();
  std::vector<sim::Grasp> out{grasp};
  for (int axis = 0; axis < 3; ++axis)
    for (double sign : {1.0, -1.0}) {
      sim::WristError move;
      move.shift = sign * offset_m * axes.col(axis);
      out.push_back(sim::with_wrist_error(grasp, move));
    }
  if (turn_rad > 0)
    for (int axis = 0; axis < 3; ++axis)
      for (double sign : {1.0, -1.0}) {
        sim::WristError turn;
        turn.rotation = sign * turn_rad * axes.col(axis);
        out.push_back(sim::with_wrist_error(grasp, turn));
      }
  return out;
}

const char* refinement_variant_name(int index) {
  static const char* const kNames[] = {"the plan itself", "+x", "-x", "+y", "-y", "+z", "-z",
                                       "+rx", "-rx", "+ry", "-ry", "+rz", "-rz"};
  static_assert(sizeof kNames / sizeof kNames[0] == kMaxRefinementVariant + 1);
  if (index < 0 || index > kMaxRefinementVariant)
    throw std::invalid_argument("refinement_variant_name: no variant " + std::to_string(index));
  return kNames[index];
}

namespace {
// The proxy the verification and the audit try grasps on; nullopt for a cloud no proxy can be
// made of (too few points, no circle, a profile the wall builder refuses).
std::optional<objects::Object> proxy_or_none(const cloud::PointCloud& cloud, const objects::ProxyOptions& options) {
  try {
    return objects::proxy_from_cloud(cloud, options);
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

// The verification step of run_placement (EvaluationOptions::verify_top): the first
// verify_top of the candidates (`executed`: each as it would be executed, the first ranked or
// with verify_per_type the best of each type) on the proxy guessed from `cloud`; the index choose_on_proxy picks (under options.verify, its errors drawn from
// `errors`), else 0. A cloud no proxy can be made of verifies nothing: 0, proxy_tried 0.
std::size_t verify_on_proxy(const hand::HandModel& hand, const cloud::PointCloud& cloud, const std::vector<sim::Grasp>& executed,
                            const EvaluationOptions& options, const Rng& errors, TrialRecord* rec) {
  const std::optional<objects::Object> proxy = proxy_or_none(cloud, options.proxy);
  if (!proxy) return 0;
  const std::size_t n = std::min(executed.size(), static_cast<std::size_t>(options.verify_top));
  const ProxyChoice chosen = choose_on_proxy(hand, *proxy, executed, n, options.trial, options.verify, errors);
  rec->proxy_tried = chosen.tried;
  rec->proxy_lifted = chosen.score;
  return chosen.index.value_or(0);
}

AuditOutcome audit_outcome(const sim::TrialResult& r) {
  return AuditOutcome{r.success_lift, r.held, r.displacement_m, r.rotation_deg};
}

// The candidate audit (EvaluationOptions::audit_top): each of the first audit_top grasps as
// executed, lift test only, on the proxy (as the verification makes it) and on `placed`.
std::vector<CandidateRecord> audit_candidates(const hand::HandModel& hand, const objects::Object& placed,
                                              const cloud::PointCloud& cloud, const infer::InferResult& result,
                                              const std::vector<std::size_t>& ranks, const std::vector<sim::Grasp>& executed,
                                              const EvaluationOptions& options) {
  sim::TrialOptions lift = options.trial;
  lift.disturbances = false;
  lift.record_interval = 0.0;
  const std::optional<objects::Object> proxy = proxy_or_none(cloud, options.proxy);
  std::vector<CandidateRecord> out;
  for (std::size_t i = 0; i < std::min(executed.size(), static_cast<std::size_t>(options.audit_top)); ++i) {
    const infer::RankedGrasp& ranked = result.grasps[ranks[i]];
    CandidateRecord c;
    c.rank = static_cast<int>(ranks[i]);
    c.grasp_type = ranked.type;
    c.example = ranked.example_id;
    c.likelihood = ranked.likelihood();
    c.proxy_made = proxy.has_value();
    if (proxy) c.proxy = audit_outcome(sim::run_trial(hand, *proxy, executed[i], lift));
    c.object = audit_outcome(sim::run_trial(hand, placed, executed[i], lift));
    out.push_back(std::move(c));
  }
  return out;
}
}  // namespace

TrialRecord run_placement(const learn::GraspModels& models, const hand::HandModel& hand, const objects::Object& object,
                          int placement, const EvaluationOptions& options, const Progress& progress,
                          TrialDetail* detail) {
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
  if (detail) {
    *detail = TrialDetail{};
    detail->placed = placed;
    detail->camera = camera;
    detail->cloud = sensed.cloud;
    detail->planner = options.planner == Planner::kRandom ? "random" : "inference";
  }
  Pose predicted_wrist;
  Eigen::VectorXd predicted_configuration;
  const std::string planner = options.planner == Planner::kRandom ? "random" : "inference";
  // What plans_out keeps of this trial: the record's fields so far, the raw plan (recorded
  // motor signal) if there is one, and why there is none otherwise.
  auto keep = [&](const std::string& reason, const sim::Grasp* recorded) {
    if (options.plans_out.empty()) return;
    PlanRecord kept;
    kept.object = object.name;
    kept.placement = placement;
    kept.seed = options.seed;
    kept.planner = planner;
    kept.grasps = rec.grasps;
    kept.reason = reason;
    kept.rank = rec.rank;
    kept.proxy_tried = rec.proxy_tried;
    kept.proxy_lifted = rec.proxy_lifted;
    kept.refined = rec.refined;
    kept.refine_tried = rec.refine_tried;
    if (recorded) {
      kept.grasp = *recorded;
      kept.grasp_type = rec.grasp_type;
      kept.example = rec.example;
      kept.likelihood = rec.likelihood;
      kept.predicted_world_T_wrist = predicted_wrist;
      kept.predicted_configuration = predicted_configuration;
    }
    write_file_atomic(options.plans_out + "/" + scene_file_name(object.name, placement), plan_record_json(kept));
  };

  // With plans kept, execute what a replay will read back: the plan file renormalises each
  // quaternion (a last-bit change that a long trial could amplify), so read it back here too.
  auto as_kept = [&](sim::Grasp g) {
    if (options.plans_out.empty()) return g;
    sim::GraspPlan one;
    one.grasps.push_back(std::move(g));
    return sim::parse_grasp_plan(sim::grasp_plan_to_json(one), "plan").grasps.front();
  };

  const auto t0 = std::chrono::steady_clock::now();
  double audit_s = 0.0;  // the candidate audit's wall time, left out of infer_s
  sim::Grasp grasp, recorded;  // recorded: the plan with its recorded motor signal, as kept
  if (!options.replay_plans.empty()) {
    const std::string path = options.replay_plans + "/" + scene_file_name(object.name, placement);
    const PlanRecord r = parse_plan_record(read_file(path), path);
    auto mismatch = [&](const std::string& what, const std::string& theirs, const std::string& ours) {
      throw std::invalid_argument(path + ": a plan for " + what + " " + theirs + ", this run's is " + ours);
    };
    if (r.object != object.name) mismatch("object", r.object, object.name);
    if (r.placement != placement) mismatch("placement", std::to_string(r.placement), std::to_string(placement));
    if (r.seed != options.seed) mismatch("seed", std::to_string(r.seed), std::to_string(options.seed));
    if (r.planner != planner) mismatch("planner", r.planner, planner);
    if (r.grasp && r.predicted_configuration.size() != hand.num_dofs())
      mismatch("a hand of", std::to_string(r.predicted_configuration.size()) + " joints", std::to_string(hand.num_dofs()));
    rec.grasps = r.grasps;
    rec.rank = r.rank;
    rec.proxy_tried = r.proxy_tried;
    rec.proxy_lifted = r.proxy_lifted;
    rec.refined = r.refined;
    rec.refine_tried = r.refine_tried;
    if (!r.grasp) {
      rec.reason = r.reason.empty() ? "no plan" : r.reason;
      return rec;
    }
    rec.grasp_type = r.grasp_type;
    rec.example = r.example;
    rec.likelihood = r.likelihood;
    predicted_wrist = r.predicted_world_T_wrist;
    predicted_configuration = r.predicted_configuration;
    grasp = options.planner == Planner::kRandom ? *r.grasp : sim::with_motor_profile(*r.grasp, options.motor_profile);
  } else {
    try {
      if (options.planner == Planner::kRandom) {
        grasp = recorded = as_kept(random_grasp(hand, sensed.cloud, plan_rng));
        rec.grasp_type = "random";
        predicted_wrist = grasp.wrist_trajectory.back().world_T_wrist;
        predicted_configuration = hand::free_space_closing(hand, std::clamp(grasp.motor.back().sigma, 0.0, 1.0));
      } else {
        infer::InferOptions io = infer::matched_to_motor(options.infer, options.motor_profile, options.reach_alpha);
        if (options.verify_per_type > 0) io.top = std::numeric_limits<int>::max();  // truncation only: the ranking is the same
        const infer::InferResult result = infer::infer(models, sensed.cloud, hand, io, plan_rng, progress);
        if (result.grasps.empty()) {
          rec.reason = "no reachable grasp found";
          rec.infer_s = seconds_since(t0);
          keep(rec.reason, nullptr);
          return rec;
        }
        rec.grasps = result.grasps.size();
        // to_grasp_plan applies the motor profile to the recorded signal: kept raw, executed with it
        const sim::GraspPlan ranked = infer::to_grasp_plan(result, hand, object.name, sim::MotorProfile::kRecorded);
        // the ranked grasps the verification and the audit try (their places in the ranking:
        // the first ones, or with verify_per_type the best of each type), each as it would be executed
        const std::size_t wanted = static_cast<std::size_t>(std::max(options.verify_top, options.audit_top));
        std::vector<std::size_t> ranks;
        std::map<std::string, int> per_type;
        for (std::size_t i = 0; i < ranked.grasps.size() && ranks.size() < wanted; ++i)
          if (options.verify_per_type == 0 || per_type[result.grasps[i].type]++ < options.verify_per_type) ranks.push_back(i);
        std::vector<sim::Grasp> executed;
        for (std::size_t i : ranks) executed.push_back(sim::with_motor_profile(as_kept(ranked.grasps[i]), options.motor_profile));
        std::size_t chosen = 0;
        Eigen::Vector3d result_shift = Eigen::Vector3d::Zero();
        Eigen::Quaterniond result_turn = Eigen::Quaterniond::Identity();
        if (options.verify_top > 0) {
          const auto tv = std::chrono::steady_clock::now();
          chosen = ranks.empty() ? 0 : ranks[verify_on_proxy(hand, sensed.cloud, executed, options, stream.split(3), &rec)];
          rec.verify_s = seconds_since(tv);
        }
        if (options.audit_top > 0) {
          const auto ta = std::chrono::steady_clock::now();
          rec.candidates = audit_candidates(hand, placed, sensed.cloud, result, ranks, executed, options);
          audit_s = seconds_since(ta);
        }
        rec.rank = static_cast<int>(chosen);
        recorded = as_kept(ranked.grasps[chosen]);
        if (options.refine_offset_m > 0) {
          const auto tr = std::chrono::steady_clock::now();
          if (const std::optional<objects::Object> proxy = proxy_or_none(sensed.cloud, options.proxy)) {
            const std::vector<sim::Grasp> moves =
                refinement_variants(recorded, options.refine_offset_m, options.refine_turn_rad);  // as kept
            std::vector<sim::Grasp> variants;  // each as it would be executed
            for (const sim::Grasp& g : moves) variants.push_back(sim::with_motor_profile(g, options.motor_profile));
            const ProxyChoice best = choose_on_proxy(hand, *proxy, variants, variants.size(), options.trial,
                                                     options.refine, stream.split(4));
            rec.refined = static_cast<int>(best.index.value_or(0));
            rec.refine_tried = best.tried;
            if (rec.refined > 0) {
              const sim::Grasp& moved = moves[static_cast<std::size_t>(rec.refined)];
              result_shift = moved.wrist_trajectory.back().world_T_wrist.position -
                             recorded.wrist_trajectory.back().world_T_wrist.position;
              // a turn keeps the final position (result_shift ~0) and turns the final frame
              result_turn = moved.wrist_trajectory.back().world_T_wrist.rotation *
                            recorded.wrist_trajectory.back().world_T_wrist.rotation.conjugate();
              recorded = as_kept(moved);
            }
          }
          rec.verify_s += seconds_since(tr);
        }
        grasp = sim::with_motor_profile(recorded, options.motor_profile);
        rec.grasp_type = result.grasps[chosen].type;
        rec.example = result.grasps[chosen].example_id;
        rec.likelihood = result.grasps[chosen].likelihood();
        predicted_wrist = result.grasps[chosen].world_T_wrist;
        predicted_wrist.position += result_shift;  // the refinement's move (zero without one)
        if (rec.refined > kRefinementMoves) {  // a turn: about the final wrist position, which the prediction is near
          const Eigen::Vector3d p_e = recorded.wrist_trajectory.back().world_T_wrist.position;
          predicted_wrist.position = p_e + result_turn * (predicted_wrist.position - p_e);
          predicted_wrist.rotation = (result_turn * predicted_wrist.rotation).normalized();
        }
        predicted_configuration = result.grasps[chosen].configuration;
      }
    } catch (const std::invalid_argument& e) {
      rec.reason = std::string("planning failed: ") + e.what();
      rec.infer_s = seconds_since(t0);
      keep(rec.reason, nullptr);
      return rec;
    }
    keep("", &recorded);
  }
  rec.infer_s = options.replay_plans.empty() ? seconds_since(t0) - audit_s : 0.0;  // the audit is not the planning's

  const auto t1 = std::chrono::steady_clock::now();
  sim::TrialOptions trial = options.trial;
  // Recording only reads the simulation's state: with a detail, keep the first and last
  // states (an interval longer than any trial), else nothing.
  trial.record_interval = detail ? 1000.0 : 0.0;
  if (options.wrist_error_m > 0 || options.wrist_error_rad > 0) {
    Rng error_rng = stream.split(2).split(options.wrist_error_seed);
    grasp = sim::with_wrist_error(grasp, sim::random_wrist_error(options.wrist_error_m, options.wrist_error_rad, error_rng));
  }
  sim::TrialResult verdict = sim::run_trial(hand, placed, grasp, trial);
  rec.trial_s = seconds_since(t1);
  rec.success_lift = verdict.success_lift;
  rec.success_strict = verdict.success_strict;
  rec.displacement_m = verdict.displacement_m;
  rec.rotation_deg = verdict.rotation_deg;
  rec.held = verdict.held;
  rec.seat_displacement_m = verdict.seat_displacement_m;
  rec.seat_rotation_deg = verdict.seat_rotation_deg;
  rec.reason = verdict.reason;
  if (detail) {
    detail->executed = true;
    detail->grasp = grasp;
    detail->world_T_wrist = predicted_wrist;
    detail->configuration = predicted_configuration;
    detail->trial = std::move(verdict);
  }
  return rec;
}

std::vector<TrialRecord> evaluate(const learn::GraspModels& models, const hand::HandModel& hand,
                                  const std::vector<objects::Object>& objects, const EvaluationOptions& options,
                                  const Progress& progress, const TrialObserver& observer) {
  options.validate();
  std::vector<std::pair<const objects::Object*, int>> tasks;  // (object, placement), in order
  for (const objects::Object& object : objects)
    for (int k = 0; k < options.placements; ++k) tasks.emplace_back(&object, k);
  const int total = static_cast<int>(tasks.size());

  std::mutex progress_mutex;
  Progress locked;
  if (progress)
    locked = [&](const std::string& line) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      progress(line);
    };
  std::vector<TrialRecord> out;
  out.reserve(tasks.size());
  auto report = [&](TrialRecord r, const TrialDetail& detail) {
    if (observer) observer(r, detail);
    if (locked) {
      char line[256];
      std::snprintf(line, sizeof line, "[%d/%d] %s placement %d: %s, lift %s, strict %s (infer %.1f s, trial %.1f s)",
                    static_cast<int>(out.size()) + 1, total, r.object.c_str(), r.placement,
                    r.grasp_type.empty() ? "no grasp" : r.grasp_type.c_str(), r.success_lift ? "yes" : "no",
                    r.success_strict ? "yes" : "no", r.infer_s, r.trial_s);
      std::string text = line;
      if (r.proxy_tried > 0) {
        char v[128];
        std::snprintf(v, sizeof v, "; verified: rank %d after %d proxy trial(s)%s (%.1f s)", r.rank, r.proxy_tried,
                      r.proxy_lifted ? "" : ", none lifted", r.verify_s);
        text += v;
      }
      if (r.refine_tried > 0) {
        text += std::string("; refined: ") + refinement_variant_name(std::clamp(r.refined, 0, kMaxRefinementVariant)) + " after " +
                std::to_string(r.refine_tried) + " proxy trial(s)";
      }
      locked(text);
    }
    out.push_back(std::move(r));
  };
  auto run = [&](int i, TrialDetail* detail) {
    return run_placement(models, hand, *tasks[static_cast<std::size_t>(i)].first, tasks[static_cast<std::size_t>(i)].second,
                         options, locked, detail);
  };

  const int jobs = std::min(options.jobs, total);
  if (jobs <= 1) {
    for (int i = 0; i < total; ++i) {
      TrialDetail detail;
      TrialRecord r = run(i, observer ? &detail : nullptr);
      report(std::move(r), detail);
    }
    return out;
  }

  // Workers take placements in order; the calling thread reports them in order as they finish.
  std::vector<std::optional<std::pair<TrialRecord, TrialDetail>>> done(tasks.size());
  std::mutex mutex;
  std::condition_variable finished;
  std::atomic<int> next{0};
  std::exception_ptr error;
  auto worker = [&] {
    for (int i = next++; i < total; i = next++) {
      try {
        TrialDetail detail;
        TrialRecord r = run(i, observer ? &detail : nullptr);
        std::lock_guard<std::mutex> lock(mutex);
        done[static_cast<std::size_t>(i)].emplace(std::move(r), std::move(detail));
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        next = total;  // no new placements
      }
      finished.notify_all();
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < jobs; ++t) threads.emplace_back(worker);
  for (int i = 0; i < total; ++i) {
    std::pair<TrialRecord, TrialDetail> result;
    {
      std::unique_lock<std::mutex> lock(mutex);
      finished.wait(lock, [&] { return done[static_cast<std::size_t>(i)].has_value() || error; });
      if (!done[static_cast<std::size_t>(i)]) break;  // an error, and this placement will not come
      result = std::move(*done[static_cast<std::size_t>(i)]);
      done[static_cast<std::size_t>(i)].reset();
    }
    try {
      report(std::move(result.first), result.second);
    } catch (...) {  // the observer failed (e.g. a scene it could not write): stop the workers
      std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      next = total;
      break;
    }
  }
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  return out;
}

std::string records_csv(const std::vector<TrialRecord>& records) {
  std::ostringstream s;
  s << "object,placement,azimuth_deg,shift_x_m,shift_y_m,coverage,cloud_points,grasps,grasp_type,example,likelihood,"
       "success_lift,success_strict,displacement_m,rotation_deg,reason,infer_s,trial_s,held,seat_displacement_m,"
       "seat_rotation_deg,rank,proxy_tried,proxy_lifted,verify_s,refined,refine_tried\n";
  for (const TrialRecord& r : records)
    s << csv_field(r.object) << ',' << r.placement << ',' << csv_number(r.azimuth_deg) << ',' << csv_number(r.shift_x_m)
      << ',' << csv_number(r.shift_y_m) << ',' << csv_number(r.coverage) << ',' << r.cloud_points << ',' << r.grasps << ','
      << r.grasp_type << ',' << (r.example >= 0 ? std::to_string(r.example) : "") << ','
      << (r.grasp_type.empty() ? "" : csv_number(r.likelihood)) << ',' << (r.success_lift ? 1 : 0) << ','
      << (r.success_strict ? 1 : 0) << ',' << csv_number(r.displacement_m) << ',' << csv_number(r.rotation_deg) << ','
      << csv_field(r.reason) << ',' << csv_number(r.infer_s) << ',' << csv_number(r.trial_s) << ',' << (r.held ? 1 : 0)
      << ',' << csv_number(r.seat_displacement_m) << ',' << csv_number(r.seat_rotation_deg) << ',' << r.rank << ','
      << r.proxy_tried << ',' << r.proxy_lifted << ',' << csv_number(r.verify_s) << ',' << r.refined << ','
      << r.refine_tried << '\n';
  return s.str();
}

std::string audit_csv(const std::vector<TrialRecord>& records) {
  auto outcome = [&](const AuditOutcome& o) {
    return std::to_string(o.lift ? 1 : 0) + ',' + std::to_string(o.held ? 1 : 0) + ',' + csv_number(o.displacement_m) + ',' +
           csv_number(o.rotation_deg);
  };
  std::ostringstream s;
  s << "object,placement,rank,executed,grasp_type,example,likelihood,proxy_made,proxy_lift,proxy_held,"
       "proxy_displacement_m,proxy_rotation_deg,object_lift,object_held,object_displacement_m,object_rotation_deg\n";
  for (const TrialRecord& r : records)
    for (const CandidateRecord& c : r.candidates)
      s << csv_field(r.object) << ',' << r.placement << ',' << c.rank << ',' << (c.rank == r.rank ? 1 : 0) << ','
        << c.grasp_type << ',' << c.example << ',' << csv_number(c.likelihood) << ',' << (c.proxy_made ? 1 : 0) << ','
        << outcome(c.proxy) << ',' << outcome(c.object) << '\n';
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

namespace {
Rate rate_of(const std::vector<TrialRecord>& records, bool TrialRecord::*outcome) {
  int s = 0;
  for (const TrialRecord& r : records) s += r.*outcome ? 1 : 0;
  return wilson(s, static_cast<int>(records.size()));
}
}  // namespace

Rate lift_rate(const std::vector<TrialRecord>& records) { return rate_of(records, &TrialRecord::success_lift); }
Rate strict_rate(const std::vector<TrialRecord>& records) { return rate_of(records, &TrialRecord::success_strict); }
Rate held_rate(const std::vector<TrialRecord>& records) { return rate_of(records, &TrialRecord::held); }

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

// --- scenes -------------------------------------------------------------------------------

void SceneOptions::validate() const {
  if (max_cloud_points < 1) throw std::invalid_argument("scene: max_cloud_points must be >= 1");
  if (hand_segments < 3) throw std::invalid_argument("scene: hand_segments must be >= 3, got " + std::to_string(hand_segments));
  if (max_object_triangles < 1) throw std::invalid_argument("scene: max_object_triangles must be >= 1");
}

std::vector<std::size_t> subsample_indices(std::size_t n, std::size_t max) {
  if (max < 1) throw std::invalid_argument("subsample_indices: max must be >= 1");
  std::vector<std::size_t> idx;
  const std::size_t m = std::min(n, max);
  idx.reserve(m);
  for (std::size_t i = 0; i < m; ++i)
    idx.push_back(n <= max ? i : i * n / max);
  return idx;
}

cloud::TriangleMesh simplify_mesh(const cloud::TriangleMesh& mesh, std::size_t max_triangles) {
  if (max_triangles < 1) throw std::invalid_argument("simplify_mesh: max_triangles must be >= 1");
  if (mesh.triangles.size() <= max_triangles || mesh.vertices.empty()) return mesh;
  const Eigen::Vector3d lo = mesh.min_corner();
  const double extent = (mesh.max_corner() - lo).maxCoeff();
  for (double cell = 0.002;; cell *= 2.0) {
    std::map<std::array<long, 3>, int> cells;
    std::vector<Eigen::Vector3d> sum;
    std::vector<int> count;
    std::vector<int> remap(mesh.vertices.size());
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
      const Eigen::Vector3d c = (mesh.vertices[v] - lo) / cell;
      const std::array<long, 3> key{static_cast<long>(std::floor(c.x())), static_cast<long>(std::floor(c.y())),
                                    static_cast<long>(std::floor(c.z()))};
      auto [it, inserted] = cells.emplace(key, static_cast<int>(sum.size()));
      if (inserted) {
        sum.push_back(Eigen::Vector3d::Zero());
        count.push_back(0);
      }
      sum[static_cast<std::size_t>(it->second)] += mesh.vertices[v];
      ++count[static_cast<std::size_t>(it->second)];
      remap[v] = it->second;
    }
    cloud::TriangleMesh out;
    std::set<std::array<int, 3>> seen;
    for (const Eigen::Vector3i& t : mesh.triangles) {
      const int a = remap[static_cast<std::size_t>(t.x())], b = remap[static_cast<std::size_t>(t.y())],
                c = remap[static_cast<std::size_t>(t.z())];
      if (a == b || b == c || a == c) continue;
      std::array<int, 3> key{a, b, c};
      std::sort(key.begin(), key.end());
      if (!seen.insert(key).second) continue;
      out.triangles.emplace_back(a, b, c);
    }
    if (out.triangles.size() <= max_triangles || cell > extent) {
      // Keep only the vertices triangles use, in order of first use.
      std::vector<int> used(sum.size(), -1);
      for (Eigen::Vector3i& t : out.triangles)
        for (int k = 0; k < 3; ++k) {
          int& u = used[static_cast<std::size_t>(t[k])];
          if (u < 0) {
            u = static_cast<int>(out.vertices.size());
            out.vertices.push_back(sum[static_cast<std::size_t>(t[k])] / count[static_cast<std::size_t>(t[k])]);
          }
          t[k] = u;
        }
      return out;
    }
  }
}

namespace {

hand::HandMesh posed_mesh(const hand::HandModel& hand, const Pose& world_T_wrist, const Eigen::VectorXd& q, int segments) {
  hand::HandData data(hand);
  hand::forward_kinematics(hand, data, world_T_wrist, q);
  return hand::collision_mesh(hand, data, segments);
}

}  // namespace

Scene make_scene(const hand::HandModel& hand, const TrialRecord& record, const TrialDetail& detail, std::uint64_t seed,
                 const SceneOptions& options) {
  options.validate();
  Scene s;
  s.object = record.object;
  s.placement = record.placement;
  s.seed = seed;
  s.planner = detail.planner;
  s.camera_position = detail.camera.position();
  s.camera_target = detail.camera.target;
  s.camera_fov_y_deg = detail.camera.fov_y_deg;
  s.camera_width = detail.camera.width;
  s.camera_height = detail.camera.height;
  s.cloud_points_total = detail.cloud.points.size();
  s.cloud_indices = subsample_indices(detail.cloud.points.size(), options.max_cloud_points);
  s.cloud.reserve(s.cloud_indices.size());
  for (std::size_t i : s.cloud_indices) s.cloud.push_back(detail.cloud.points[i]);
  s.world_T_object_rest = detail.placed.table_T_object;
  if (!detail.placed.mesh.triangles.empty())
    s.object_mesh = simplify_mesh(objects::world_mesh(detail.placed), options.max_object_triangles);
  s.grasp_type = record.grasp_type;
  s.example = record.example;
  s.likelihood = record.likelihood;
  s.success_lift = record.success_lift;
  s.success_strict = record.success_strict;
  s.displacement_m = record.displacement_m;
  s.rotation_deg = record.rotation_deg;
  s.held = record.held;
  s.reason = record.reason;
  s.executed = detail.executed;
  if (!detail.executed) return s;
  s.predicted_world_T_wrist = detail.world_T_wrist;
  s.predicted_configuration = hand.clamp(detail.configuration);
  s.predicted_hand = posed_mesh(hand, s.predicted_world_T_wrist, s.predicted_configuration, options.hand_segments);
  const sim::TrialResult& t = detail.trial;
  if (t.equilibrium.valid) {
    s.simulated_state = "equilibrium";
    s.simulated_world_T_wrist = t.equilibrium.world_T_wrist;
    s.simulated_configuration = hand.clamp(t.equilibrium.configuration);
    s.simulated_world_T_object = t.equilibrium.world_T_object;
  } else if (!t.trajectory.empty()) {
    s.simulated_state = "last state";
    s.simulated_world_T_wrist = t.trajectory.back().world_T_wrist;
    s.simulated_configuration = hand.clamp(t.trajectory.back().configuration);
    s.simulated_world_T_object = t.trajectory.back().world_T_object;
  }
  if (!s.simulated_state.empty())
    s.simulated_hand = posed_mesh(hand, s.simulated_world_T_wrist, s.simulated_configuration, options.hand_segments);
  return s;
}

namespace {

/// A number rounded to `digits` decimals, shortest form ("0.12", "-3", "null" if not finite).
std::string jnum(double x, int digits = 4) {
  if (!std::isfinite(x)) return "null";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, x);
  std::string t = b;
  if (t.find('.') != std::string::npos) {
    while (t.back() == '0') t.pop_back();
    if (t.back() == '.') t.pop_back();
  }
  if (t == "-0") t = "0";
  return t;
}

std::string jstr(const std::string& s) {
  std::string o = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += static_cast<char>(c);
    } else if (c < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
    } else {
      o += static_cast<char>(c);
    }
  }
  return o + "\"";
}

std::string jvec3(const Eigen::Vector3d& v) { return "[" + jnum(v.x()) + "," + jnum(v.y()) + "," + jnum(v.z()) + "]"; }

std::string jpose(const Pose& p) {
  const Eigen::Quaterniond& q = p.rotation;
  return "[" + jnum(p.position.x(), 6) + "," + jnum(p.position.y(), 6) + "," + jnum(p.position.z(), 6) + "," +
         jnum(q.w(), 6) + "," + jnum(q.x(), 6) + "," + jnum(q.y(), 6) + "," + jnum(q.z(), 6) + "]";
}

std::string jvector(const Eigen::VectorXd& v, int digits = 6) {
  std::string o = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) o += (i ? "," : "") + jnum(v[i], digits);
  return o + "]";
}

std::string jpoints(const std::vector<Eigen::Vector3d>& pts) {
  std::string o = "[";
  for (std::size_t i = 0; i < pts.size(); ++i)
    o += (i ? "," : "") + jnum(pts[i].x()) + "," + jnum(pts[i].y()) + "," + jnum(pts[i].z());
  return o + "]";
}

std::string jtriangles(const std::vector<Eigen::Vector3i>& tris) {
  std::string o = "[";
  for (std::size_t i = 0; i < tris.size(); ++i)
    o += (i ? "," : "") + std::to_string(tris[i].x()) + "," + std::to_string(tris[i].y()) + "," + std::to_string(tris[i].z());
  return o + "]";
}

std::string jhand(const hand::HandMesh& m) {
  std::string o = "{\"vertices\":" + jpoints(m.vertices) + ",\n  \"triangles\":" + jtriangles(m.triangles) +
                  ",\n  \"triangle_link\":[";
  for (std::size_t i = 0; i < m.triangle_link.size(); ++i) o += (i ? "," : "") + std::to_string(m.triangle_link[i]);
  return o + "]}";
}

}  // namespace

std::string scene_json(const Scene& s, const hand::HandModel& hand) {
  std::string o = "{\"format_version\":1,\"object\":" + jstr(s.object) + ",\"placement\":" + std::to_string(s.placement) +
                  ",\"seed\":" + std::to_string(s.seed) + ",\"planner\":" + jstr(s.planner) + ",\n";
  o += "\"camera\":{\"position\":" + jvec3(s.camera_position) + ",\"target\":" + jvec3(s.camera_target) +
       ",\"fov_y_deg\":" + jnum(s.camera_fov_y_deg, 6) + ",\"width\":" + std::to_string(s.camera_width) +
       ",\"height\":" + std::to_string(s.camera_height) + "},\n";
  o += "\"cloud\":{\"points_total\":" + std::to_string(s.cloud_points_total) + ",\"points\":" + jpoints(s.cloud) + "},\n";
  o += "\"object_mesh\":{\"world_T_object\":" + jpose(s.world_T_object_rest) + ",\"vertices\":" +
       jpoints(s.object_mesh.vertices) + ",\n  \"triangles\":" + jtriangles(s.object_mesh.triangles) + "},\n";
  if (s.executed) {
    o += "\"grasp\":{\"type\":" + jstr(s.grasp_type) + ",\"example\":" + std::to_string(s.example) +
         ",\"likelihood\":" + jnum(s.likelihood, 6) + ",\"world_T_wrist\":" + jpose(s.predicted_world_T_wrist) +
         ",\"configuration\":" + jvector(s.predicted_configuration) + ",\n \"hand_mesh\":" + jhand(s.predicted_hand) +
         "},\n";
  } else {
    o += "\"grasp\":null,\n";
  }
  if (!s.simulated_state.empty()) {
    o += "\"simulated\":{\"state\":" + jstr(s.simulated_state) + ",\"world_T_wrist\":" + jpose(s.simulated_world_T_wrist) +
         ",\"configuration\":" + jvector(s.simulated_configuration) + ",\"world_T_object\":" +
         jpose(s.simulated_world_T_object) + ",\n \"hand_mesh\":" + jhand(s.simulated_hand) + "},\n";
  } else {
    o += "\"simulated\":null,\n";
  }
  o += "\"verdict\":{\"success_lift\":" + std::string(s.success_lift ? "true" : "false") +
       ",\"success_strict\":" + std::string(s.success_strict ? "true" : "false") + ",\"displacement_m\":" +
       jnum(s.displacement_m, 6) + ",\"rotation_deg\":" + jnum(s.rotation_deg, 4) +
       ",\"held\":" + std::string(s.held ? "true" : "false") + ",\"reason\":" + jstr(s.reason) +
       "},\n";
  o += "\"link_names\":[";
  for (int l = 0; l < hand.num_links(); ++l) o += (l ? "," : "") + jstr(hand.link(l).name);
  return o + "]}\n";
}

std::string scene_file_name(const std::string& object, int placement) {
  std::string name = object;
  const std::size_t slash = name.find_last_of("/\\");
  if (slash != std::string::npos) name = name.substr(slash + 1);
  for (char& c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) c = '_';
  if (name.empty()) name = "object";
  return name + "__p" + std::to_string(placement) + ".json";
}

namespace {

nlohmann::json pose_json(const Pose& p) {
  return {p.position.x(), p.position.y(), p.position.z(), p.rotation.w(), p.rotation.x(), p.rotation.y(), p.rotation.z()};
}

}  // namespace

std::string plan_record_json(const PlanRecord& r) {
  nlohmann::json j;
  j["format_version"] = 1;
  j["object"] = r.object;
  j["placement"] = r.placement;
  j["seed"] = r.seed;
  j["planner"] = r.planner;
  j["grasps"] = r.grasps;
  j["reason"] = r.reason;
  j["verification"] = {{"rank", r.rank}, {"proxy_tried", r.proxy_tried}, {"proxy_lifted", r.proxy_lifted}};
  j["refinement"] = {{"refined", r.refined}, {"refine_tried", r.refine_tried}};
  if (r.grasp) {
    j["grasp_type"] = r.grasp_type;
    j["example"] = r.example;
    j["likelihood"] = r.likelihood;
    j["predicted"] = {{"world_T_wrist", pose_json(r.predicted_world_T_wrist)},
                      {"configuration", std::vector<double>(r.predicted_configuration.data(),
                                                            r.predicted_configuration.data() + r.predicted_configuration.size())}};
    sim::GraspPlan plan;
    plan.grasps.push_back(*r.grasp);
    j["plan"] = nlohmann::json::parse(sim::grasp_plan_to_json(plan));
  }
  return j.dump(1) + "\n";
}

PlanRecord parse_plan_record(const std::string& text, const std::string& name) {
  auto bad = [&](const std::string& what) { throw std::invalid_argument(name + ": " + what); };
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    bad(std::string("not JSON: ") + e.what());
  }
  if (!j.is_object()) bad("not a plan record (a JSON object expected)");
  PlanRecord r;
  try {
    if (j.at("format_version").get<int>() != 1) bad("format_version " + j.at("format_version").dump() + " is not 1");
    r.object = j.at("object").get<std::string>();
    r.placement = j.at("placement").get<int>();
    r.seed = j.at("seed").get<std::uint64_t>();
    r.planner = j.at("planner").get<std::string>();
    r.grasps = j.at("grasps").get<std::size_t>();
    r.reason = j.at("reason").get<std::string>();
    if (j.contains("verification")) {  // (absent in older plans: no verification)
      const nlohmann::json& v = j.at("verification");
      r.rank = v.at("rank").get<int>();
      r.proxy_tried = v.at("proxy_tried").get<int>();
      r.proxy_lifted = v.at("proxy_lifted").get<int>();
      if (r.rank < 0 || r.proxy_tried < 0 || r.proxy_lifted < 0 || r.proxy_lifted > r.proxy_tried ||
          (r.proxy_tried > 0 && r.rank >= r.proxy_tried))
        bad("verification " + v.dump() + " is not a rank within the grasps tried");
    }
    if (j.contains("refinement")) {  // (absent in older plans: no refinement)
      const nlohmann::json& v = j.at("refinement");
      r.refined = v.at("refined").get<int>();
      r.refine_tried = v.at("refine_tried").get<int>();
      if (r.refined < 0 || r.refined > kMaxRefinementVariant || r.refine_tried < 0 || (r.refined > 0 && r.refine_tried == 0))
        bad("refinement " + v.dump() + " is not a variant (0-" + std::to_string(kMaxRefinementVariant) + ") of the trials run");
    }
    if (j.contains("plan")) {
      r.grasp_type = j.at("grasp_type").get<std::string>();
      r.example = j.at("example").get<int>();
      r.likelihood = j.at("likelihood").get<double>();
      const std::vector<double> w = j.at("predicted").at("world_T_wrist").get<std::vector<double>>();
      const std::vector<double> q = j.at("predicted").at("configuration").get<std::vector<double>>();
      // (JSON holds no NaN, and the parser refuses an overflow such as 1e999: all finite)
      if (w.size() != 7) bad("predicted.world_T_wrist has " + std::to_string(w.size()) + " values, not 7");
      r.predicted_world_T_wrist = Pose(Eigen::Vector3d(w[0], w[1], w[2]), Eigen::Quaterniond(w[3], w[4], w[5], w[6]));
      r.predicted_configuration = Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size()));
      const sim::GraspPlan plan = sim::parse_grasp_plan(j.at("plan").dump(), name);
      if (plan.grasps.size() != 1) bad("plan holds " + std::to_string(plan.grasps.size()) + " grasps, not 1");
      r.grasp = plan.grasps.front();
    }
  } catch (const nlohmann::json::exception& e) {
    bad(std::string("not a plan record: ") + e.what());
  }
  return r;
}

}  // namespace basin::eval
