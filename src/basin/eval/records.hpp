// basin/eval/records.hpp — what one trial of the experiment leaves: its record, the rows of
// results.csv and audit.csv, and the plan it kept (plans_out) for a replay.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "basin/choice/audit.hpp"
#include "basin/core/pose.hpp"
#include "basin/sim/trial.hpp"

namespace basin::eval {

/// The outcome of one trial (one row of results.csv).
struct TrialRecord {
  std::string object;
  int placement = 0;
  double azimuth_deg = 0.0;     ///< the object's turn about the vertical
  double shift_x_m = 0.0, shift_y_m = 0.0;
  double coverage = 0.0;
  std::size_t cloud_points = 0;
  std::size_t grasps = 0;        ///< ranked grasps found
  std::string grasp_type;        ///< "" when no grasp was found
  int example = -1;
  double likelihood = 0.0;       ///< normalised log-likelihood (Eq. 24) of the executed grasp
  bool success_lift = false;
  bool success_strict = false;
  double displacement_m = 0.0;
  double rotation_deg = 0.0;
  /// The trial's `held` diagnostic (sim/trial.hpp: lifted, then held within the limits over the hold,
  /// re-seating during the lift allowed) and the re-seat (NaN if the hold was not reached).
  bool held = false;
  double seat_displacement_m = std::numeric_limits<double>::quiet_NaN();
  double seat_rotation_deg = std::numeric_limits<double>::quiet_NaN();
  std::string reason;            ///< why the trial failed ("" on strict success)
  double infer_s = 0.0;           ///< planning, the verification included (the candidate audit not)
  double trial_s = 0.0;
  /// The verification step (choice::ChoiceOptions::verify_top): the executed grasp's place in
  /// the ranking (0: the best), how many grasps were tried on the proxy (it stops at the first
  /// that lifts it), whether the executed one lifted it (1) or none did (0), and its wall time.
  /// 0, 0, 0 without verification.
  int rank = 0;
  int proxy_tried = 0;
  int proxy_lifted = 0;
  double verify_s = 0.0;
  /// The local refinement (choice::ChoiceOptions::refine_offset_m): which of
  /// choice::refinement_variants was executed (0: the plan itself, also without refinement;
  /// 1..6: moved along +x, -x, +y, -y, +z, -z of its final wrist frame) and how many proxy
  /// trials it ran (its time is in verify_s).
  int refined = 0;
  int refine_tried = 0;
  /// The randomised judge (EvaluationOptions::judge): the executed plan run once more under
  /// physics and an error of execution drawn for this trial (sim/judge.hpp). Its verdicts and
  /// diagnostics as above, its wall time, and the draw in one line (sim::describe). judged is
  /// false where it did not run (no plan, or the judge off): the columns are then empty.
  bool judged = false;
  bool judged_lift = false;
  bool judged_strict = false;
  bool judged_held = false;
  double judged_displacement_m = 0.0;
  double judged_rotation_deg = 0.0;
  std::string judged_reason;
  double judge_s = 0.0;
  std::string judge_draw;
  /// The candidate audit's rows (choice::ChoiceOptions::audit_top; empty without it), by rank.
  std::vector<choice::CandidateRecord> candidates;
};

/// results.csv: header `object,placement,azimuth_deg,shift_x_m,shift_y_m,coverage,
/// cloud_points,grasps,grasp_type,example,likelihood,success_lift,success_strict,
/// displacement_m,rotation_deg,reason,infer_s,trial_s,held,seat_displacement_m,
/// seat_rotation_deg,rank,proxy_tried,proxy_lifted,verify_s,refined,refine_tried,judged_lift,
/// judged_strict,judged_held,judged_displacement_m,judged_rotation_deg,judged_reason,judge_s,
/// judge_draw` (successes and held 1/0; empty where undefined, the judged columns where the
/// judge did not run; the diagnostic, verification and judge columns last, so readers of an
/// older header keep working).
std::string records_csv(const std::vector<TrialRecord>& records);

/// audit.csv: one row per audited candidate, trials in order, header `object,placement,rank,
/// executed,grasp_type,example,likelihood,proxy_made,proxy_lift,proxy_held,
/// proxy_displacement_m,proxy_rotation_deg,object_lift,object_held,object_displacement_m,
/// object_rotation_deg` (executed: the trial executed this rank; booleans 1/0; NaN empty).
std::string audit_csv(const std::vector<TrialRecord>& records);

/// One trial's plan as EvaluationOptions::plans_out keeps it, JSON (format_version 1):
/// "object", "placement", "seed", "planner", "grasps" (how many were ranked), "reason" (why
/// there is no plan, else ""), "grasp_type", "example", "likelihood", "predicted"
/// ({"world_T_wrist": [x y z qw qx qy qz], "configuration": [...]}) and "plan" (a grasp plan,
/// the format `basin infer` writes, holding the executed grasp with the RECORDED motor
/// signal, or none),
/// and "verification" ({"rank", "proxy_tried", "proxy_lifted"}; optional on reading: plans
/// kept before it existed had no verification, 0, 0, 0), and "refinement" ({"refined",
/// "refine_tried"}, choice::ChoiceOptions::refine_offset_m; optional on reading: 0, 0).
struct PlanRecord {
  std::string object;
  int placement = 0;
  std::uint64_t seed = 0;
  std::string planner;
  std::size_t grasps = 0;
  std::string reason;
  std::string grasp_type;
  int example = -1;
  double likelihood = 0.0;
  Pose predicted_world_T_wrist;
  Eigen::VectorXd predicted_configuration;
  std::optional<formats::Grasp> grasp;
  int rank = 0;          ///< TrialRecord::rank, proxy_tried, proxy_lifted (the verification step)
  int proxy_tried = 0;
  int proxy_lifted = 0;
  int refined = 0;       ///< TrialRecord::refined, refine_tried (the local refinement)
  int refine_tried = 0;
};
inline constexpr int kPlanRecordFormatVersion = 1;
std::string plan_record_json(const PlanRecord& record);
/// Parses plan_record_json's output; a basin::FileError "<name>: <field>: <what>" for bad content.
PlanRecord parse_plan_record(const std::string& json_text, const std::string& name);

}  // namespace basin::eval
