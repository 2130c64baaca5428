// Simulator benchmarks: the wall time of one full grasp trial (approach 1 s, close 0.5 s,
// settle 0.5 s, lift 1 s, hold 2 s, six 2 s disturbances = 17 s simulated at 1 ms; the rest
// rule of sim/trial.hpp ends the hold and the disturbances early, the *FullPhases variants
// run them for their full durations), its lift-only variant, the levers of
// docs/performance-trial.md on it (ODE's QuickStep; other time steps, *Step/<µs>, with the
// contacts' CFM/ERP as they are or rescaled to keep their spring, *StepSpring), one trial on
// the colander (152 primitive shapes), one free-space step, and one step of the colander
// resting on the table (with and without contact thinning).
// Counters: steps_per_s (simulated steps per wall second) and us_per_step; for the trials also
// per phase (the last iteration): <phase>_ms, _steps, _us_step and _contacts (contact joints
// per step), the profile of docs/performance-trial.md; and the verdict's measures:
// hold_disp_um, hold_rot_deg (the hold's maxima), dist_disp_um, dist_rot_deg (the largest
// over the disturbances), holds, strict.
//   build/bin/bench_sim --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <algorithm>
#include <string>

#include <benchmark/benchmark.h>

#include "basin/hand/hand_model.hpp"
#include "basin/objects/object.hpp"
#include "basin/sim/teacher.hpp"
#include "basin/sim/trial.hpp"
#include "basin/sim/world.hpp"

namespace {

using namespace basin;

const hand::HandModel& softhand() {
  static const hand::HandModel h = hand::HandModel::softhand();
  return h;
}

formats::Grasp teacher_grasp(int example) {
  const sim::TeacherTarget t = sim::teacher_targets()[static_cast<std::size_t>(example)];
  return sim::reach_grasp(t, 0.07, 1.0);
}

void run(benchmark::State& state, const char* object_name, int example, bool disturbances, bool rest_rule = true,
         int quickstep_iterations = 0, double time_step = 0.0, bool same_contact_spring = false) {
  const objects::Object object = objects::make_object(object_name);
  const formats::Grasp g = teacher_grasp(example);
  sim::TrialOptions options;
  options.disturbances = disturbances;
  options.rest.enabled = rest_rule;
  options.world.quickstep_iterations = quickstep_iterations;
  if (time_step > 0.0) {
    options.world.time_step = time_step;
    options.world.allow_large_step = true;
    if (same_contact_spring) {
      // ODE's soft contact is a spring kp = erp / (h·cfm) and damper kd = (1 − erp) / cfm:
      // keep the default's kp and kd at the new step.
      const sim::WorldOptions d;
      const double kp = d.contact_erp / (d.time_step * d.contact_cfm), kd = (1.0 - d.contact_erp) / d.contact_cfm;
      options.world.contact_cfm = 1.0 / (time_step * kp + kd);
      options.world.contact_erp = time_step * kp / (time_step * kp + kd);
    }
  }
  options.stop_on_failure = false;
  options.record_interval = 0.01;
  long steps = 0;
  bool ok = true, strict = true;
  sim::TrialResult last;
  for (auto _ : state) {
    sim::TrialResult r = sim::run_trial(softhand(), object, g, options);
    steps += r.steps;
    ok = ok && r.success_lift;
    strict = strict && r.success_strict;
    // Through a const copy: DoNotOptimize on a non-const double lvalue (its "+m,r" constraint)
    // let GCC hand back a general register's bits, which overwrote the measure.
    const double displacement = r.displacement_m;
    benchmark::DoNotOptimize(displacement);
    last = std::move(r);
  }
  // Where the time goes (the last iteration): per phase, wall ms, µs per step, contact joints per step.
  for (int p = 0; p < sim::kNumTrialPhases; ++p) {
    if (last.phase_steps[p] == 0) continue;
    const std::string name = sim::phase_name(static_cast<sim::TrialPhase>(p));
    const double n = static_cast<double>(last.phase_steps[p]);
    state.counters[name + "_ms"] = 1e3 * last.phase_wall_time_s[p];
    state.counters[name + "_steps"] = n;
    state.counters[name + "_us_step"] = 1e6 * last.phase_wall_time_s[p] / n;
    state.counters[name + "_contacts"] = static_cast<double>(last.phase_contacts[p]) / n;
  }
  static const char* directions[6] = {"px", "mx", "py", "my", "pz", "mz"};
  for (std::size_t k = 0; k < last.disturbances.size() && k < 6; ++k) {
    state.counters[std::string("disturb_") + directions[k] + "_ms"] = 1e3 * last.disturbances[k].wall_time_s;
    state.counters[std::string("disturb_") + directions[k] + "_steps"] = static_cast<double>(last.disturbances[k].steps);
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["us_per_step"] =
      benchmark::Counter(static_cast<double>(steps) * 1e-6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  // The verdict's measures (the last iteration): the hold's, and the largest disturbance's.
  state.counters["hold_disp_um"] = 1e6 * last.displacement_m;
  state.counters["hold_rot_deg"] = last.rotation_deg;
  double dist_mm = 0.0, dist_deg = 0.0;
  for (const sim::DisturbanceResult& d : last.disturbances) {
    dist_mm = std::max(dist_mm, 1e3 * d.displacement_m);
    dist_deg = std::max(dist_deg, d.rotation_deg);
  }
  if (disturbances) {
    state.counters["dist_disp_um"] = 1e3 * dist_mm;
    state.counters["dist_rot_deg"] = dist_deg;
  }
  state.counters["holds"] = ok ? 1 : 0;
  if (disturbances) state.counters["strict"] = strict ? 1 : 0;
}

// The full protocol (17 s simulated) on the saucepan's handle grasp (teacher example handle 0).
void BM_FullTrialSaucepanHandle(benchmark::State& state) { run(state, "saucepan", 6, true); }
BENCHMARK(BM_FullTrialSaucepanHandle)->Unit(benchmark::kMillisecond)->Iterations(1);

// The same with every phase run for its full duration (no rest rule): the long path.
void BM_FullTrialSaucepanHandleFullPhases(benchmark::State& state) { run(state, "saucepan", 6, true, false); }
BENCHMARK(BM_FullTrialSaucepanHandleFullPhases)->Unit(benchmark::kMillisecond)->Iterations(1);

// The same with ODE's iterative dWorldQuickStep (arg: iterations) instead of dWorldStep: a
// lever weighed in docs/performance-trial.md; holds/strict say whether the grasp survived.
void BM_FullTrialSaucepanHandleQuickStep(benchmark::State& state) {
  run(state, "saucepan", 6, true, true, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_FullTrialSaucepanHandleQuickStep)->Arg(20)->Arg(100)->Unit(benchmark::kMillisecond)->Iterations(1);

// The same at another fixed time step (arg: µs; 1000 is the default): a lever weighed in
// docs/performance-trial.md (the stability bound of world.hpp allows up to 2.36 ms).
void BM_FullTrialSaucepanHandleStep(benchmark::State& state) {
  run(state, "saucepan", 6, true, true, 0, 1e-6 * static_cast<double>(state.range(0)));
}
BENCHMARK(BM_FullTrialSaucepanHandleStep)->Arg(1000)->Arg(1250)->Arg(1500)->Arg(2000)->Unit(benchmark::kMillisecond)->Iterations(1);
void BM_LiftTrialSaucepanHandleStep(benchmark::State& state) {
  run(state, "saucepan", 6, false, true, 0, 1e-6 * static_cast<double>(state.range(0)));
}
BENCHMARK(BM_LiftTrialSaucepanHandleStep)->Arg(1000)->Arg(1250)->Arg(1500)->Arg(2000)->Unit(benchmark::kMillisecond)->Iterations(1);

// The same, the contacts' ODE spring and damper kept at the 1 ms default's (contact CFM and ERP
// rescaled for the step).
void BM_FullTrialSaucepanHandleStepSpring(benchmark::State& state) {
  run(state, "saucepan", 6, true, true, 0, 1e-6 * static_cast<double>(state.range(0)), true);
}
BENCHMARK(BM_FullTrialSaucepanHandleStepSpring)->Arg(1250)->Arg(1500)->Arg(2000)->Unit(benchmark::kMillisecond)->Iterations(1);

// Lift test only (5 s simulated).
void BM_LiftTrialSaucepanHandle(benchmark::State& state) { run(state, "saucepan", 6, false); }
BENCHMARK(BM_LiftTrialSaucepanHandle)->Unit(benchmark::kMillisecond)->Iterations(1);
void BM_LiftTrialSaucepanHandleFullPhases(benchmark::State& state) { run(state, "saucepan", 6, false, false); }
BENCHMARK(BM_LiftTrialSaucepanHandleFullPhases)->Unit(benchmark::kMillisecond)->Iterations(1);

// The full protocol on the colander's rim grasp (teacher example rim 0).
void BM_FullTrialColanderRim(benchmark::State& state) { run(state, "colander", 0, true); }
BENCHMARK(BM_FullTrialColanderRim)->Unit(benchmark::kMillisecond)->Iterations(1);

// One step of the hand alone (free space, closing).
void BM_FreeSpaceStep(benchmark::State& state) {
  sim::Simulation s(softhand(), nullptr, sim::WorldOptions{}, Pose(), 0.0);
  s.set_motor(0.5);
  for (auto _ : state) benchmark::DoNotOptimize(s.step());
}
BENCHMARK(BM_FreeSpaceStep)->Unit(benchmark::kMicrosecond);

// One step of the colander resting on the table (foot ring: 84 contact points, thinned to
// 16 joints by default; arg 0 = no thinning), the hand far above it.
void BM_ColanderRestingStep(benchmark::State& state) {
  const objects::Object colander = objects::make_object("colander");
  sim::WorldOptions options;
  options.max_object_table_contacts = static_cast<int>(state.range(0));
  sim::Simulation s(softhand(), &colander, options, Pose(Eigen::Vector3d(0, 0, 0.8), Eigen::Quaterniond::Identity()), 0.0);
  for (int k = 0; k < 100; ++k) s.step();  // settled
  for (auto _ : state) benchmark::DoNotOptimize(s.step());
  state.counters["table_contacts"] = s.contacts().object_table_contacts;
}
BENCHMARK(BM_ColanderRestingStep)->Arg(16)->Arg(0)->Unit(benchmark::kMicrosecond);

}  // namespace
