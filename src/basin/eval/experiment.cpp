#include "basin/eval/experiment.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <utility>

#include "basin/choice/choice.hpp"
#include "basin/core/io.hpp"
#include "basin/core/rng.hpp"
#include "basin/eval/baselines.hpp"
#include "basin/eval/scene.hpp"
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

const char* planner_name(Planner planner) { return planner == Planner::kRandom ? "random" : "inference"; }

}  // namespace

void EvaluationOptions::validate() const {
  infer.validate();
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
  try {
    judge_ranges.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("evaluation: ") + e.what());
  }
  choice.validate();
  if (choice.audits() && !replay_plans.empty())
    throw std::invalid_argument("evaluation: choice.audit_top with replay_plans (a replay keeps only the executed plan of '" +
                                replay_plans + "', not the ranked ones)");
  if (choice.audits() && planner == Planner::kRandom)
    throw std::invalid_argument("evaluation: choice.audit_top with the random planner (it ranks no grasps)");
  if (choice.refines() && planner == Planner::kRandom)
    throw std::invalid_argument("evaluation: choice.refine_offset_m with the random planner (it plans no grasps to refine)");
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

// --- one trial: sense, plan (or replay), keep, execute ----------------------------------------

namespace {

/// What a trial's view gave: the object placed, the camera, the cloud, the trial's stream.
struct Sensed {
  objects::Object placed;
  cloud::CameraParams camera;
  cloud::SensedCloud view;
  Rng stream;
};

/// A trial's plan: the grasp as executed (the motor profile applied), with its recorded
/// motor signal as plans_out keeps it, and the predicted equilibrium.
struct Plan {
  formats::Grasp executed;
  formats::Grasp recorded;
  Pose predicted_world_T_wrist;
  Eigen::VectorXd predicted_configuration;
};

// Step 1: the object placed and seen once; the record's placement and view columns.
Sensed sense_placement(const objects::Object& object, int placement, const EvaluationOptions& options, TrialRecord* rec) {
  rec->object = object.name;
  rec->placement = placement;
  Eigen::Vector2d shift;
  objects::Object placed = place_object(object, placement, options.seed, &rec->azimuth_deg, &shift);
  rec->shift_x_m = shift.x();
  rec->shift_y_m = shift.y();
  const cloud::CameraParams camera = objects::camera_looking_at(placed, options.camera);
  const Rng stream = Rng(options.seed).split(name_hash(object.name)).split(static_cast<std::uint64_t>(placement));
  Rng sense_rng = stream.split(0);
  cloud::SensedCloud view = cloud::sense(objects::world_mesh(placed), camera, sense_rng);
  rec->coverage = view.coverage;
  rec->cloud_points = view.cloud.points.size();
  return Sensed{std::move(placed), camera, std::move(view), stream};
}

// The plan as a replay will read it back: the plan file renormalises each quaternion (a
// last-bit change that a long trial could amplify), so with plans kept it is read back here too.
formats::Grasp read_back(formats::Grasp g) {
  formats::GraspPlan one;
  one.grasps.push_back(std::move(g));
  return formats::parse_grasp_plan(formats::grasp_plan_to_json(one), "plan").grasps.front();
}

// Step 2, the random baseline: its plan for the trial's cloud, executed as it is.
Plan random_plan(const hand::HandModel& hand, const Sensed& s, const choice::Execution& execution, TrialRecord* rec) {
  Rng plan_rng = s.stream.split(1);
  Plan p;
  p.recorded = execution.kept(random_grasp(hand, s.view.cloud, plan_rng));
  p.executed = p.recorded;
  rec->grasp_type = "random";
  p.predicted_world_T_wrist = p.executed.wrist_trajectory.back().world_T_wrist;
  p.predicted_configuration = hand::free_space_closing(hand, std::clamp(p.executed.motor.back().sigma, 0.0, 1.0));
  return p;
}

// Step 2, inference and the choice after it; nullopt when inference found no grasp.
std::optional<Plan> inferred_plan(const learn::GraspModels& models, const hand::HandModel& hand, const Sensed& s,
                                  const EvaluationOptions& options, const choice::Execution& execution,
                                  const Progress& progress, TrialRecord* rec, double* audit_s) {
  Rng plan_rng = s.stream.split(1);
  const infer::InferResult result = infer::infer(models, s.view.cloud, hand, options.infer, plan_rng, progress);
  if (result.grasps.empty()) {
    rec->reason = "no reachable grasp found";
    return std::nullopt;
  }
  rec->grasps = result.grasps.size();
  // to_grasp_plan applies the motor profile to the recorded signal: kept raw, executed with it
  const formats::GraspPlan ranked = infer::to_grasp_plan(result, hand, s.placed.name, formats::MotorProfile::kRecorded);
  choice::Choice c = choice::choose(hand, s.view.cloud, s.placed, result, ranked.grasps, options.choice, execution);
  rec->rank = static_cast<int>(c.rank);
  rec->proxy_tried = c.proxy_tried;
  rec->proxy_lifted = c.proxy_lifted;
  rec->verify_s = c.verify_s;
  rec->refined = c.refined;
  rec->refine_tried = c.refine_tried;
  rec->candidates = std::move(c.candidates);
  *audit_s = c.audit_s;
  const infer::RankedGrasp& chosen = result.grasps[c.rank];
  rec->grasp_type = chosen.type;
  rec->example = chosen.example_id;
  rec->likelihood = chosen.likelihood();
  Plan p;
  p.executed = formats::with_motor_profile(c.plan, options.motor_profile);
  p.recorded = std::move(c.plan);
  p.predicted_world_T_wrist = c.predicted_world_T_wrist;
  p.predicted_configuration = chosen.configuration;
  return p;
}

// The columns a kept plan shares with the trial's record: the ranking's size, the
// verification's and the refinement's (TrialRecord to PlanRecord when kept, back when replayed).
template <class From, class To>
void copy_choice_columns(const From& from, To* to) {
  to->grasps = from.grasps;
  to->rank = from.rank;
  to->proxy_tried = from.proxy_tried;
  to->proxy_lifted = from.proxy_lifted;
  to->refined = from.refined;
  to->refine_tried = from.refine_tried;
}

// Step 3: what plans_out keeps of the trial: the record's fields so far, the raw plan
// (recorded motor signal) if there is one, and why there is none otherwise.
void keep_plan(const std::string& object, int placement, const EvaluationOptions& options, const TrialRecord& rec,
               const Plan* plan) {
  if (options.plans_out.empty()) return;
  PlanRecord kept;
  kept.object = object;
  kept.placement = placement;
  kept.seed = options.seed;
  kept.planner = planner_name(options.planner);
  kept.reason = plan ? "" : rec.reason;
  copy_choice_columns(rec, &kept);
  if (plan) {
    kept.grasp = plan->recorded;
    kept.grasp_type = rec.grasp_type;
    kept.example = rec.example;
    kept.likelihood = rec.likelihood;
    kept.predicted_world_T_wrist = plan->predicted_world_T_wrist;
    kept.predicted_configuration = plan->predicted_configuration;
  }
  write_file_atomic(options.plans_out + "/" + scene_file_name(object, placement), plan_record_json(kept));
}

// Steps 2 and 3 of a trial that plans: the random baseline's plan or inference's and the
// choice's, kept (plans_out); nullopt when there is none (rec->reason says why).
std::optional<Plan> plan_trial(const learn::GraspModels& models, const hand::HandModel& hand, const Sensed& s, int placement,
                               const EvaluationOptions& options, const Progress& progress, TrialRecord* rec) {
  const auto t0 = std::chrono::steady_clock::now();
  double audit_s = 0.0;  // the candidate audit's wall time, left out of infer_s
  choice::Execution execution;
  execution.trial = options.trial;
  execution.motor_profile = options.motor_profile;
  if (!options.plans_out.empty()) execution.keep = read_back;
  execution.refine_errors = s.stream.split(4);
  std::optional<Plan> plan;
  try {
    if (options.planner == Planner::kRandom)
      plan = random_plan(hand, s, execution, rec);
    else
      plan = inferred_plan(models, hand, s, options, execution, progress, rec, &audit_s);
  } catch (const std::invalid_argument& e) {
    rec->reason = std::string("planning failed: ") + e.what();
    plan.reset();
  }
  rec->infer_s = seconds_since(t0) - audit_s;  // the audit is not the planning's
  keep_plan(s.placed.name, placement, options, *rec, plan ? &*plan : nullptr);
  return plan;
}

// Step 2 of a replay: the kept plan of an earlier run (options.replay_plans), checked against
// this trial; nullopt when the earlier trial had none (rec->reason says why).
std::optional<Plan> replayed_plan(const hand::HandModel& hand, const std::string& object, int placement,
                                  const EvaluationOptions& options, TrialRecord* rec) {
  const std::string path = options.replay_plans + "/" + scene_file_name(object, placement);
  const PlanRecord r = parse_plan_record(read_file(path), path);
  auto mismatch = [&](const std::string& what, const std::string& theirs, const std::string& ours) {
    throw std::invalid_argument(path + ": a plan for " + what + " " + theirs + ", this run's is " + ours);
  };
  const std::string planner = planner_name(options.planner);
  if (r.object != object) mismatch("object", r.object, object);
  if (r.placement != placement) mismatch("placement", std::to_string(r.placement), std::to_string(placement));
  if (r.seed != options.seed) mismatch("seed", std::to_string(r.seed), std::to_string(options.seed));
  if (r.planner != planner) mismatch("planner", r.planner, planner);
  if (r.grasp && r.predicted_configuration.size() != hand.num_dofs())
    mismatch("a hand of", std::to_string(r.predicted_configuration.size()) + " joints", std::to_string(hand.num_dofs()));
  copy_choice_columns(r, rec);
  if (!r.grasp) {
    rec->reason = r.reason.empty() ? "no plan" : r.reason;
    return std::nullopt;
  }
  rec->grasp_type = r.grasp_type;
  rec->example = r.example;
  rec->likelihood = r.likelihood;
  Plan p;
  p.recorded = *r.grasp;
  p.executed = options.planner == Planner::kRandom ? *r.grasp : formats::with_motor_profile(*r.grasp, options.motor_profile);
  p.predicted_world_T_wrist = r.predicted_world_T_wrist;
  p.predicted_configuration = r.predicted_configuration;
  return p;
}

// Step 4: the plan executed on the placed object (with the error of execution, if any); the
// record's verdict columns.
void execute_plan(const hand::HandModel& hand, const Sensed& s, const Plan& plan, const EvaluationOptions& options,
                  TrialRecord* rec, TrialDetail* detail) {
  const auto t1 = std::chrono::steady_clock::now();
  sim::TrialOptions trial = options.trial;
  // Recording only reads the simulation's state: with a detail, keep the first and last
  // states (an interval longer than any trial), else nothing.
  trial.record_interval = detail ? 1000.0 : 0.0;
  formats::Grasp grasp = plan.executed;
  if (options.wrist_error_m > 0 || options.wrist_error_rad > 0) {
    Rng error_rng = s.stream.split(2).split(options.wrist_error_seed);
    grasp = formats::with_wrist_error(grasp, formats::random_wrist_error(options.wrist_error_m, options.wrist_error_rad, error_rng));
  }
  sim::TrialResult verdict = sim::run_trial(hand, s.placed, grasp, trial);
  rec->trial_s = seconds_since(t1);
  rec->success_lift = verdict.success_lift;
  rec->success_strict = verdict.success_strict;
  rec->displacement_m = verdict.displacement_m;
  rec->rotation_deg = verdict.rotation_deg;
  rec->held = verdict.held;
  rec->seat_displacement_m = verdict.seat_displacement_m;
  rec->seat_rotation_deg = verdict.seat_rotation_deg;
  rec->reason = verdict.reason;
  if (detail) {
    detail->executed = true;
    detail->grasp = std::move(grasp);
    detail->world_T_wrist = plan.predicted_world_T_wrist;
    detail->configuration = plan.predicted_configuration;
    detail->trial = std::move(verdict);
  }
}

// Step 5: the randomised judge's trial of the same plan (EvaluationOptions::judge): physics,
// object and error of execution drawn from the trial's stream 5, which nothing else draws from.
void judge_plan(const hand::HandModel& hand, const Sensed& s, const Plan& plan, const EvaluationOptions& options,
                TrialRecord* rec) {
  const auto t0 = std::chrono::steady_clock::now();
  Rng rng = s.stream.split(5);
  const sim::JudgeDraw draw = sim::draw_judge(options.judge_ranges, rng);
  sim::TrialOptions trial = sim::judged_options(options.trial, draw);
  trial.record_interval = 0.0;
  const sim::TrialResult verdict =
      sim::run_trial(hand, sim::judged_object(s.placed, draw), sim::judged_grasp(plan.executed, draw), trial);
  rec->judged = true;
  rec->judged_lift = verdict.success_lift;
  rec->judged_strict = verdict.success_strict;
  rec->judged_held = verdict.held;
  rec->judged_displacement_m = verdict.displacement_m;
  rec->judged_rotation_deg = verdict.rotation_deg;
  rec->judged_reason = verdict.reason;
  rec->judge_s = seconds_since(t0);
  rec->judge_draw = sim::describe(draw);
}

}  // namespace

TrialRecord run_placement(const learn::GraspModels& models, const hand::HandModel& hand, const objects::Object& object,
                          int placement, const EvaluationOptions& options, const Progress& progress,
                          TrialDetail* detail) {
  TrialRecord rec;
  const Sensed s = sense_placement(object, placement, options, &rec);
  if (detail) {
    *detail = TrialDetail{};
    detail->placed = s.placed;
    detail->camera = s.camera;
    detail->cloud = s.view.cloud;
    detail->planner = planner_name(options.planner);
  }
  const std::optional<Plan> plan = options.replay_plans.empty()
                                       ? plan_trial(models, hand, s, placement, options, progress, &rec)
                                       : replayed_plan(hand, object.name, placement, options, &rec);
  if (plan) execute_plan(hand, s, *plan, options, &rec, detail);
  if (plan && options.judge) judge_plan(hand, s, *plan, options, &rec);
  return rec;
}

// --- every trial: in order, `jobs` at a time ------------------------------------------------

namespace {

/// evaluate's progress line for trial `index` (0-based) of `total`.
std::string progress_line(const TrialRecord& r, int index, int total) {
  char line[256];
  std::snprintf(line, sizeof line, "[%d/%d] %s placement %d: %s, lift %s, strict %s (infer %.1f s, trial %.1f s)", index + 1,
                total, r.object.c_str(), r.placement, r.grasp_type.empty() ? "no grasp" : r.grasp_type.c_str(),
                r.success_lift ? "yes" : "no", r.success_strict ? "yes" : "no", r.infer_s, r.trial_s);
  std::string text = line;
  if (r.judged) {
    text += std::string("; judged: lift ") + (r.judged_lift ? "yes" : "no") + ", strict " + (r.judged_strict ? "yes" : "no");
  }
  if (r.proxy_tried > 0) {
    char v[128];
    std::snprintf(v, sizeof v, "; verified: rank %d after %d proxy trial(s)%s (%.1f s)", r.rank, r.proxy_tried,
                  r.proxy_lifted ? "" : ", none lifted", r.verify_s);
    text += v;
  }
  if (r.refine_tried > 0)
    text += std::string("; refined: ") +
            choice::refinement_variant_name(std::clamp(r.refined, 0, choice::kMaxRefinementVariant)) + " after " +
            std::to_string(r.refine_tried) + " proxy trial(s)";
  return text;
}

using RunTrial = std::function<TrialRecord(int, TrialDetail*)>;
using ReportTrial = std::function<void(TrialRecord, const TrialDetail&)>;

// Trials 0..total-1 on `jobs` worker threads, taken in order; the calling thread reports them
// in order as they finish. An exception in a trial or in `report` stops the workers (no new
// trials) and is rethrown once they have ended.
void run_concurrently(int total, int jobs, bool want_detail, const RunTrial& run, const ReportTrial& report) {
  std::vector<std::optional<std::pair<TrialRecord, TrialDetail>>> done(static_cast<std::size_t>(total));
  std::mutex mutex;
  std::condition_variable finished;
  std::atomic<int> next{0};
  std::exception_ptr error;
  auto fail = [&] {  // with `mutex` held
    if (!error) error = std::current_exception();
    next = total;  // no new trials
  };
  auto worker = [&] {
    for (int i = next++; i < total; i = next++) {
      try {
        TrialDetail detail;
        TrialRecord r = run(i, want_detail ? &detail : nullptr);
        std::lock_guard<std::mutex> lock(mutex);
        done[static_cast<std::size_t>(i)].emplace(std::move(r), std::move(detail));
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        fail();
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
      if (!done[static_cast<std::size_t>(i)]) break;  // an error, and this trial will not come
      result = std::move(*done[static_cast<std::size_t>(i)]);
      done[static_cast<std::size_t>(i)].reset();
    }
    try {
      report(std::move(result.first), result.second);
    } catch (...) {  // the observer failed (e.g. a scene it could not write): stop the workers
      std::lock_guard<std::mutex> lock(mutex);
      fail();
      break;
    }
  }
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace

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
  const ReportTrial report = [&](TrialRecord r, const TrialDetail& detail) {
    if (observer) observer(r, detail);
    if (locked) locked(progress_line(r, static_cast<int>(out.size()), total));
    out.push_back(std::move(r));
  };
  const RunTrial run = [&](int i, TrialDetail* detail) {
    const auto& [object, placement] = tasks[static_cast<std::size_t>(i)];
    return run_placement(models, hand, *object, placement, options, locked, detail);
  };

  const int jobs = std::min(options.jobs, total);
  if (jobs > 1) {
    run_concurrently(total, jobs, static_cast<bool>(observer), run, report);
    return out;
  }
  for (int i = 0; i < total; ++i) {
    TrialDetail detail;
    TrialRecord r = run(i, observer ? &detail : nullptr);
    report(std::move(r), detail);
  }
  return out;
}

}  // namespace basin::eval
