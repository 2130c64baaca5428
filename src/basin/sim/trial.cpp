// One grasp trial. See trial.hpp.
#include "basin/sim/trial.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "basin/core/csv.hpp"
#include "basin/core/io.hpp"
#include "basin/formats/json_io.h"

namespace basin::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

void check_duration(double v, const char* name, bool allow_zero = true) {
  if (!std::isfinite(v) || v < 0.0 || (!allow_zero && v == 0.0))
    throw std::invalid_argument(std::string("TrialOptions: ") + name + " must be finite and " + (allow_zero ? ">= 0" : "> 0") +
                                ", got " + std::to_string(v));
}

std::string fmt(const char* format, double v) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

const char* direction_name(int k) {
  static const char* names[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  return names[k];
}

// One trial's simulation and what it has measured so far. Its phases (below) return false
// when the trial ends with them (the simulation failed, or the lift test did), and
// run_trial then ends it with finish().
struct Runner {
  const hand::HandModel& hand;
  const objects::Object& object;
  const TrialOptions& options;
  Simulation sim;
  TrialResult& result;
  long record_every = 0;
  TrialPhase phase = TrialPhase::kApproach;
  std::chrono::steady_clock::time_point wall_start, phase_clock;
  // reference (equilibrium) object pose in the wrist frame
  Pose wrist_T_object_ref;
  Eigen::Vector3d wrist_p_com_ref = Eigen::Vector3d::Zero();
  double com_z_equilibrium = 0.0;  // the object's centre of mass at the equilibrium, world z
  RestDetector rest;               // the hold's and the disturbances' rest rule
  // The hold's maxima: from the equilibrium (success_lift) and from the hold's start (held).
  double max_d = 0.0, max_r = 0.0;
  double hold_d = 0.0, hold_r = 0.0;
  bool lift_failed = false, held_failed = false;

  Runner(const hand::HandModel& h, const objects::Object& o, const formats::Grasp& g, const TrialOptions& opt, TrialResult& r)
      : hand(h), object(o), options(opt), sim(h, &o, opt.world, g.wrist_at(0.0), g.motor_at(0.0)), result(r),
        rest(opt.rest, opt.world.time_step) {
    record_every = opt.record_interval > 0.0 ? std::max(1L, std::lround(opt.record_interval / opt.world.time_step)) : 0;
  }

  void record() {
    TrialSample s;
    s.t = sim.time();
    s.phase = phase;
    s.world_T_wrist = sim.wrist_pose();
    s.configuration = sim.configuration();
    s.motor = sim.motor();
    s.tension = sim.tendon_tension();
    s.world_T_object = sim.object_pose();
    result.trajectory.push_back(std::move(s));
  }

  bool step() {
    const bool ok = sim.step();
    const int p = static_cast<int>(phase);
    ++result.phase_steps[p];
    const ContactSummary& c = sim.contacts();
    long n = c.object_table_contacts + c.object_obstacle_contacts;
    for (std::size_t l = 0; l < c.object_contacts_per_link.size(); ++l)
      n += c.object_contacts_per_link[l] + c.table_contacts_per_link[l] + c.obstacle_contacts_per_link[l];
    result.phase_contacts[p] += n;
    if (ok && record_every > 0 && sim.steps() % record_every == 0) record();
    return ok;
  }

  /// Current displacement (m) and rotation (deg) of the object relative to the wrist, from
  /// the equilibrium reference.
  void relative_motion(double& displacement, double& rotation_deg) const {
    relative_motion_from(wrist_T_object_ref, wrist_p_com_ref, displacement, rotation_deg);
  }
  /// The same from another reference (the object's pose and centre of mass in the wrist frame).
  void relative_motion_from(const Pose& wrist_T_object_from, const Eigen::Vector3d& wrist_p_com_from,
                            double& displacement, double& rotation_deg) const {
    const Pose wrist_T_world = sim.wrist_pose().inverse();
    const Eigen::Vector3d p = wrist_T_world * sim.object_com();
    const Pose wrist_T_object = wrist_T_world * sim.object_pose();
    displacement = (p - wrist_p_com_from).norm();
    rotation_deg = rotation_angle(wrist_T_object.rotation, wrist_T_object_from.rotation) * 180.0 / kPi;
  }

  long steps_for(double duration) const { return std::lround(duration / options.world.time_step); }

  /// Feeds the rest detector this step's sample: the object in the wrist frame, q.
  bool at_rest(RestDetector& rest) const {
    const Pose wrist_T_world = sim.wrist_pose().inverse();
    return rest.update(wrist_T_world * sim.object_com(), (wrist_T_world * sim.object_pose()).rotation, sim.raw_configuration());
  }

  /// Whether maxima (d, r) reach the limits of the verdicts.
  bool exceeds(double d, double r) const { return d >= options.max_displacement || r >= options.max_rotation_deg; }
  /// Whether maxima (d, r) stay below the limits over `left` seconds at the rest rule's drift rates.
  bool stays_within(double d, double r, double left) const {
    return RestDetector::stays_below(d, options.rest.drift_rate_m(), left, options.max_displacement) &&
           RestDetector::stays_below(r, options.rest.drift_rate_deg(), left, options.max_rotation_deg);
  }

  void begin_phase(TrialPhase p);
  bool done_after(TrialPhase p) const { return options.last_phase == p; }
  /// Ends the trial: the last phase's wall time, the verdict of an unstable simulation, the
  /// last sample, the counts.
  TrialResult finish();
  /// Ends the trial after a phase that options.last_phase stops at, saying so.
  TrialResult stop(const std::string& reason) {
    result.reason = reason;
    return finish();
  }

  bool approach(const formats::Grasp& grasp);
  bool close();
  bool settle();
  bool lift();
  bool hold();
  void track_hold(const Pose& wrist_T_object_seat, const Eigen::Vector3d& wrist_p_com_seat);
  bool hold_settled(long steps_left) const;
  bool lift_verdict();
  void disturb();
  bool push(int k, double weight, long steps, DisturbanceResult& dr);
};

}  // namespace

const char* phase_name(TrialPhase phase) {
  switch (phase) {
    case TrialPhase::kApproach: return "approach";
    case TrialPhase::kClose: return "close";
    case TrialPhase::kSettle: return "settle";
    case TrialPhase::kLift: return "lift";
    case TrialPhase::kHold: return "hold";
    case TrialPhase::kDisturb: return "disturb";
  }
  return "?";
}

void RestRule::validate() const {
  auto check = [](double v, const char* name) {
    if (!std::isfinite(v) || v <= 0.0)
      throw std::invalid_argument(std::string("RestRule: ") + name + " must be finite and > 0, got " + std::to_string(v));
  };
  check(window, "window");
  check(position_tolerance, "position_tolerance");
  check(rotation_tolerance_deg, "rotation_tolerance_deg");
  check(joint_tolerance, "joint_tolerance");
}

RestDetector::RestDetector(const RestRule& rule, double time_step) : rule_(rule) {
  rule.validate();
  if (!std::isfinite(time_step) || time_step <= 0.0)
    throw std::invalid_argument("RestDetector: time_step must be finite and > 0, got " + std::to_string(time_step));
  window_steps_ = std::max(1L, std::lround(rule.window / time_step));
}

bool RestDetector::update(const Eigen::Vector3d& wrist_p_com, const Eigen::Quaterniond& wrist_R_object, const Eigen::VectorXd& q) {
  if (!wrist_p_com.allFinite() || !wrist_R_object.coeffs().allFinite() || !q.allFinite()) {
    count_ = -1;  // the next finite sample starts again
    return false;
  }
  const bool within = count_ >= 0 && q.size() == q0_.size() && (wrist_p_com - p0_).norm() <= rule_.position_tolerance &&
                      rotation_angle(wrist_R_object, r0_) * 180.0 / kPi <= rule_.rotation_tolerance_deg &&
                      (q.size() == 0 || (q - q0_).cwiseAbs().maxCoeff() <= rule_.joint_tolerance);
  if (within) {
    ++count_;
  } else {
    p0_ = wrist_p_com;
    r0_ = wrist_R_object;
    q0_ = q;
    count_ = 0;
  }
  return at_rest();
}

void TrialOptions::validate() const {
  world.validate();
  rest.validate();
  check_duration(close_duration, "close_duration");
  check_duration(settle_duration, "settle_duration");
  check_duration(squeeze_duration, "squeeze_duration");
  if (!std::isfinite(close_motor) || close_motor < 0.0 || close_motor > 1.0)
    throw std::invalid_argument("TrialOptions: close_motor must be in [0, 1], got " + std::to_string(close_motor));
  if (!std::isfinite(lift_height)) throw std::invalid_argument("TrialOptions: lift_height must be finite");
  check_duration(lift_duration, "lift_duration", false);
  check_duration(hold_duration, "hold_duration");
  check_duration(disturbance_duration, "disturbance_duration");
  check_duration(max_displacement, "max_displacement", false);
  check_duration(max_rotation_deg, "max_rotation_deg", false);
  check_duration(record_interval, "record_interval");
}

// --- the trial's phases ---------------------------------------------------------------------

namespace {

void Runner::begin_phase(TrialPhase p) {
  const auto now = std::chrono::steady_clock::now();
  result.phase_wall_time_s[static_cast<int>(phase)] += std::chrono::duration<double>(now - phase_clock).count();
  phase_clock = now;
  phase = p;
  result.last_phase_run = p;
}

TrialResult Runner::finish() {
  begin_phase(phase);
  if (!sim.ok()) {
    result.stable = false;
    result.success_lift = result.success_strict = result.held = false;
    result.reason = "unstable simulation: " + sim.failure_reason();
  }
  if (record_every > 0 && (result.trajectory.empty() || result.trajectory.back().t != sim.time())) record();
  result.steps = sim.steps();
  result.simulated_time_s = sim.time();
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return std::move(result);
}

// 1. approach: the wrist and the motor follow the grasp's trajectories.
bool Runner::approach(const formats::Grasp& grasp) {
  begin_phase(TrialPhase::kApproach);
  const double h = options.world.time_step;
  const long approach_steps = steps_for(grasp.duration());
  for (long k = 0; k < approach_steps; ++k) {
    const double t = static_cast<double>(k + 1) * h;
    sim.set_wrist_target(grasp.wrist_at(t));
    sim.set_motor(grasp.motor_at(t));
    if (!step()) return false;
  }
  return true;
}

// 2. close: the motor ramps to close_motor, then the squeeze (if any) ramps to 1.
bool Runner::close() {
  begin_phase(TrialPhase::kClose);
  const double sigma0 = sim.motor();
  const long close_steps = steps_for(options.close_duration);
  for (long k = 0; k < close_steps; ++k) {
    sim.set_motor(sigma0 + (options.close_motor - sigma0) * static_cast<double>(k + 1) / static_cast<double>(close_steps));
    if (!step()) return false;
  }
  sim.set_motor(options.close_motor);
  if (options.squeeze_duration > 0.0) {
    const long squeeze_steps = std::max(1L, steps_for(options.squeeze_duration));
    for (long k = 0; k < squeeze_steps; ++k) {
      sim.set_squeeze(static_cast<double>(k + 1) / static_cast<double>(squeeze_steps));
      if (!step()) return false;
    }
  }
  return true;
}

// 3. settle: the hand holds still; then the equilibrium, the verdicts' reference.
bool Runner::settle() {
  begin_phase(TrialPhase::kSettle);
  const long settle_steps = steps_for(options.settle_duration);
  for (long k = 0; k < settle_steps; ++k)
    if (!step()) return false;
  EquilibriumState& eq = result.equilibrium;
  eq.valid = true;
  eq.t = sim.time();
  eq.world_T_wrist = sim.wrist_pose();
  eq.configuration = sim.configuration();
  eq.motor = sim.motor();
  eq.contacts_per_link = sim.contacts().object_contacts_per_link;
  eq.world_T_object = sim.object_pose();
  eq.wrist_T_object = eq.world_T_wrist.inverse() * eq.world_T_object;
  wrist_T_object_ref = eq.wrist_T_object;
  wrist_p_com_ref = eq.world_T_wrist.inverse() * sim.object_com();
  com_z_equilibrium = sim.object_com().z();
  return true;
}

// 4. lift: the wrist rises by lift_height along a smoothstep.
bool Runner::lift() {
  begin_phase(TrialPhase::kLift);
  const EquilibriumState& eq = result.equilibrium;
  const long lift_steps = std::max(1L, steps_for(options.lift_duration));
  for (long k = 0; k < lift_steps; ++k) {
    const double s = static_cast<double>(k + 1) / static_cast<double>(lift_steps);
    Pose target = eq.world_T_wrist;
    target.position.z() += options.lift_height * s * s * (3.0 - 2.0 * s);
    sim.set_wrist_target(target);
    if (!step()) return false;
  }
  return true;
}

// 5. hold: the hand stays up; the object's motion in the hand is tracked, until the verdicts
// are settled (the rest rule) or the hold's time is up.
bool Runner::hold() {
  begin_phase(TrialPhase::kHold);
  const long hold_steps = steps_for(options.hold_duration);
  // `held`'s reference: the object in the hand as the hold begins (header comment).
  const Pose wrist_T_object_seat = sim.wrist_pose().inverse() * sim.object_pose();
  const Eigen::Vector3d wrist_p_com_seat = sim.wrist_pose().inverse() * sim.object_com();
  relative_motion(result.seat_displacement_m, result.seat_rotation_deg);
  for (long k = 0; k < hold_steps; ++k) {
    if (!step()) return false;
    track_hold(wrist_T_object_seat, wrist_p_com_seat);
    if (options.stop_on_failure && lift_failed && held_failed) break;
    if (options.rest.enabled && at_rest(rest) && hold_settled(hold_steps - k - 1) && k + 1 < hold_steps) {
      ++result.ended_at_rest;
      break;
    }
  }
  if (hold_steps == 0) relative_motion(max_d, max_r);
  return true;
}

// One step's motion into the hold's maxima.
void Runner::track_hold(const Pose& wrist_T_object_seat, const Eigen::Vector3d& wrist_p_com_seat) {
  double d = 0.0, r = 0.0;
  if (!(options.stop_on_failure && lift_failed)) {  // frozen where success_lift failed
    relative_motion(d, r);
    max_d = std::max(max_d, d);
    max_r = std::max(max_r, r);
    lift_failed = exceeds(max_d, max_r);
  }
  relative_motion_from(wrist_T_object_seat, wrist_p_com_seat, d, r);
  hold_d = std::max(hold_d, d);
  hold_r = std::max(hold_r, r);
  held_failed = exceeds(hold_d, hold_r);
}

// Whether the verdicts are settled, at rest with `steps_left` steps of the hold to go: a failed
// criterion stays failed (its maximum only grows); a passing one cannot reach its limit in the
// time left; the rise is on one side of its half-height mark by more than the object can move.
bool Runner::hold_settled(long steps_left) const {
  const double left = static_cast<double>(steps_left) * options.world.time_step;
  const double rise = sim.object_com().z() - com_z_equilibrium - 0.5 * options.lift_height;
  const bool lift_settled = lift_failed || stays_within(max_d, max_r, left);
  const bool held_settled = held_failed || (stays_within(hold_d, hold_r, left) && std::abs(rise) > options.rest.drift_rate_m() * left);
  return lift_settled && held_settled;
}

// The hold's verdicts: success_lift, held; false (the reason said) when the lift failed.
bool Runner::lift_verdict() {
  result.displacement_m = max_d;
  result.rotation_deg = max_r;
  result.success_lift = !exceeds(max_d, max_r);
  result.held = !held_failed && sim.object_com().z() - com_z_equilibrium >= 0.5 * options.lift_height;
  if (!result.success_lift) {
    result.reason = max_d >= options.max_displacement ? "moved " + fmt("%.1f cm", 100.0 * max_d) + " during the hold"
                                                      : "turned " + fmt("%.1f deg", max_r) + " during the hold";
    return false;
  }
  return true;
}

// 6. disturbances: a force of the object's weight along +x, -x, +y, -y, +z, -z in turn;
// success_strict when the object stays in the hand under each. The trial ends after it,
// whether or not the simulation failed.
void Runner::disturb() {
  begin_phase(TrialPhase::kDisturb);
  const double weight = object.mass_kg * options.world.gravity;
  const long dist_steps = steps_for(options.disturbance_duration);
  bool all_ok = true;
  for (int k = 0; k < 6; ++k) {
    DisturbanceResult dr;
    if (!push(k, weight, dist_steps, dr)) return;
    result.disturbances.push_back(dr);
    if (!dr.success && all_ok) {
      all_ok = false;
      result.reason = std::string("disturbance ") + direction_name(k) + ": " +
                      (dr.displacement_m >= options.max_displacement ? "moved " + fmt("%.1f cm", 100.0 * dr.displacement_m)
                                                                     : "turned " + fmt("%.1f deg", dr.rotation_deg));
      if (options.stop_on_failure) break;
    }
  }
  sim.set_object_force(Eigen::Vector3d::Zero());
  result.success_strict = all_ok;
  if (all_ok) result.reason.clear();
}

// Disturbance k (direction_name(k)) for at most `steps` steps, its result into `dr`; false,
// the force removed, when the simulation failed.
bool Runner::push(int k, double weight, long steps, DisturbanceResult& dr) {
  const double h = options.world.time_step;
  dr.direction = Eigen::Vector3d::Zero();
  dr.direction[k / 2] = (k % 2 == 0) ? 1.0 : -1.0;
  sim.set_object_force(weight * dr.direction);
  double dmax = 0.0, rmax = 0.0;
  const auto disturbance_start = std::chrono::steady_clock::now();
  const long steps_start = sim.steps();
  rest.reset();  // the window starts with the force
  for (long s = 0; s < steps; ++s) {
    if (!step()) {
      sim.set_object_force(Eigen::Vector3d::Zero());
      return false;
    }
    double d = 0.0, r = 0.0;
    relative_motion(d, r);
    dmax = std::max(dmax, d);
    rmax = std::max(rmax, r);
    const bool failed = dmax >= options.max_displacement || rmax >= options.max_rotation_deg;
    if (options.stop_on_failure && failed) break;
    if (options.rest.enabled && at_rest(rest) && s + 1 < steps &&
        (failed || stays_within(dmax, rmax, static_cast<double>(steps - s - 1) * h))) {
      ++result.ended_at_rest;
      break;
    }
  }
  dr.displacement_m = dmax;
  dr.rotation_deg = rmax;
  dr.steps = sim.steps() - steps_start;
  dr.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - disturbance_start).count();
  dr.success = dmax < options.max_displacement && rmax < options.max_rotation_deg;
  return true;
}

}  // namespace

TrialResult run_trial(const hand::HandModel& hand, const objects::Object& object, const formats::Grasp& grasp,
                      const TrialOptions& options) {
  options.validate();
  grasp.validate();
  const auto wall_start = std::chrono::steady_clock::now();
  TrialResult result;
  Runner run(hand, object, grasp, options, result);
  run.wall_start = wall_start;
  if (run.record_every > 0) run.record();
  run.phase_clock = std::chrono::steady_clock::now();
  if (!run.approach(grasp) || run.done_after(TrialPhase::kApproach)) return run.finish();
  if (!run.close() || run.done_after(TrialPhase::kClose)) return run.finish();
  if (!run.settle()) return run.finish();
  if (run.done_after(TrialPhase::kSettle)) return run.stop("trial stopped after settling (no lift test)");
  if (!run.lift()) return run.finish();
  if (run.done_after(TrialPhase::kLift)) return run.stop("trial stopped after the lift (no hold)");
  if (!run.hold() || !run.lift_verdict()) return run.finish();
  if (run.done_after(TrialPhase::kHold) || !options.disturbances) return run.stop("no disturbance test");
  run.disturb();
  return run.finish();
}

// --- output --------------------------------------------------------------------------------

namespace {
using formats::number_or_null;
using nlohmann::json;
}  // namespace

std::string trial_to_json(const TrialResult& r, const hand::HandModel& hand, const std::string& object_name,
                          const std::string& grasp_type, int grasp_index) {
  json j;
  j["format_version"] = 1;
  j["object"] = object_name;
  j["grasp_type"] = grasp_type;
  j["grasp_index"] = grasp_index;
  j["success_lift"] = r.success_lift;
  j["success_strict"] = r.success_strict;
  j["displacement_m"] = number_or_null(r.displacement_m);
  j["rotation_deg"] = number_or_null(r.rotation_deg);
  j["held"] = r.held;
  j["seat_displacement_m"] = number_or_null(r.seat_displacement_m);
  j["seat_rotation_deg"] = number_or_null(r.seat_rotation_deg);
  j["reason"] = r.reason;
  j["stable"] = r.stable;
  j["last_phase"] = phase_name(r.last_phase_run);
  j["ended_at_rest"] = r.ended_at_rest;
  json ds = json::array();
  for (const DisturbanceResult& d : r.disturbances)
    ds.push_back(json{{"direction", {d.direction.x(), d.direction.y(), d.direction.z()}},
                      {"displacement_m", number_or_null(d.displacement_m)},
                      {"rotation_deg", number_or_null(d.rotation_deg)},
                      {"success", d.success},
                      {"steps", d.steps},
                      {"wall_time_s", d.wall_time_s}});
  j["disturbances"] = ds;
  if (r.equilibrium.valid) {
    const EquilibriumState& e = r.equilibrium;
    json eq;
    eq["t"] = e.t;
    eq["wrist"] = formats::position_quaternion_json(e.world_T_wrist);
    json q = json::object();
    for (int k = 0; k < hand.num_dofs(); ++k) q[hand.dof_name(k)] = e.configuration[k];
    eq["configuration"] = q;
    eq["motor"] = e.motor;
    json c = json::object();
    for (int l = 0; l < hand.num_links(); ++l)
      if (e.contacts_per_link[static_cast<std::size_t>(l)] > 0) c[hand.link(l).name] = e.contacts_per_link[static_cast<std::size_t>(l)];
    eq["contacts"] = c;
    eq["object"] = formats::position_quaternion_json(e.world_T_object);
    eq["wrist_T_object"] = formats::position_quaternion_json(e.wrist_T_object);
    j["equilibrium"] = eq;
  } else {
    j["equilibrium"] = nullptr;
  }
  j["steps"] = r.steps;
  j["simulated_time_s"] = r.simulated_time_s;
  j["wall_time_s"] = r.wall_time_s;
  json pw = json::object();
  for (int p = 0; p < kNumTrialPhases; ++p)
    if (r.phase_steps[p] > 0)
      pw[phase_name(static_cast<TrialPhase>(p))] =
          json{{"steps", r.phase_steps[p]}, {"wall_time_s", r.phase_wall_time_s[p]}, {"contacts", r.phase_contacts[p]}};
  j["phases"] = pw;
  return j.dump(2) + "\n";
}

namespace {

// A sample's number in printf `format`: CsvWriter's number cell when it is finite; a
// non-finite one (an unstable trial's last sample may hold one) as printf writes it ("nan",
// "inf"), where CsvWriter would leave the cell empty.
void sample_number(CsvWriter& csv, double v, const char* format = "%.9g") {
  if (std::isfinite(v)) csv.number(v, format);
  else csv.text(fmt(format, v));
}

void pose_numbers(CsvWriter& csv, const Pose& p) {
  for (double v : {p.position.x(), p.position.y(), p.position.z(), p.rotation.w(), p.rotation.x(), p.rotation.y(), p.rotation.z()})
    sample_number(csv, v);
}

}  // namespace

void write_trial_csv(const std::string& path, const TrialResult& r, const hand::HandModel& hand) {
  std::string header = "t,phase,wrist_x,wrist_y,wrist_z,wrist_qw,wrist_qx,wrist_qy,wrist_qz";
  for (int k = 0; k < hand.num_dofs(); ++k) header += ',' + hand.dof_name(k);
  header += ",motor,tension,object_x,object_y,object_z,object_qw,object_qx,object_qy,object_qz";
  CsvWriter csv(header);
  for (const TrialSample& s : r.trajectory) {
    sample_number(csv, s.t, "%.4f");
    csv.text(phase_name(s.phase));
    pose_numbers(csv, s.world_T_wrist);
    for (int k = 0; k < s.configuration.size(); ++k) sample_number(csv, s.configuration[k]);
    sample_number(csv, s.motor);
    sample_number(csv, s.tension);
    pose_numbers(csv, s.world_T_object);
    csv.end_row();
  }
  write_file_atomic(path, csv.str());
}

}  // namespace basin::sim
