#include "basin/eval/records.hpp"

#include <cstdint>
#include <limits>

#include <nlohmann/json.hpp>

#include "basin/choice/refinement.hpp"
#include "basin/core/csv.hpp"
#include "basin/formats/json_io.h"

namespace basin::eval {

std::string records_csv(const std::vector<TrialRecord>& records) {
  CsvWriter csv(
      "object,placement,azimuth_deg,shift_x_m,shift_y_m,coverage,cloud_points,grasps,grasp_type,example,likelihood,"
      "success_lift,success_strict,displacement_m,rotation_deg,reason,infer_s,trial_s,held,seat_displacement_m,"
      "seat_rotation_deg,rank,proxy_tried,proxy_lifted,verify_s,refined,refine_tried,judged_lift,judged_strict,judged_held,"
      "judged_displacement_m,judged_rotation_deg,judged_reason,judge_s,judge_draw");
  for (const TrialRecord& r : records) {
    csv.text(r.object).integer(r.placement).number(r.azimuth_deg).number(r.shift_x_m).number(r.shift_y_m);
    csv.number(r.coverage).integer(r.cloud_points).integer(r.grasps).text(r.grasp_type);
    csv.integer_if(r.example >= 0, r.example).number_if(!r.grasp_type.empty(), r.likelihood);
    csv.flag(r.success_lift).flag(r.success_strict).number(r.displacement_m).number(r.rotation_deg).text(r.reason);
    csv.number(r.infer_s).number(r.trial_s).flag(r.held).number(r.seat_displacement_m).number(r.seat_rotation_deg);
    csv.integer(r.rank).integer(r.proxy_tried).integer(r.proxy_lifted).number(r.verify_s);
    csv.integer(r.refined).integer(r.refine_tried);
    const bool j = r.judged;
    csv.flag_if(j, r.judged_lift).flag_if(j, r.judged_strict).flag_if(j, r.judged_held);
    csv.number_if(j, r.judged_displacement_m).number_if(j, r.judged_rotation_deg).text(r.judged_reason);
    csv.number_if(j, r.judge_s).text(r.judge_draw).end_row();
  }
  return csv.str();
}

std::string audit_csv(const std::vector<TrialRecord>& records) {
  CsvWriter csv(
      "object,placement,rank,executed,grasp_type,example,likelihood,proxy_made,proxy_lift,proxy_held,"
      "proxy_displacement_m,proxy_rotation_deg,object_lift,object_held,object_displacement_m,object_rotation_deg");
  auto outcome = [&](const choice::AuditOutcome& o) {
    csv.flag(o.lift).flag(o.held).number(o.displacement_m).number(o.rotation_deg);
  };
  for (const TrialRecord& r : records)
    for (const choice::CandidateRecord& c : r.candidates) {
      csv.text(r.object).integer(r.placement).integer(c.rank).flag(c.rank == r.rank).text(c.grasp_type);
      csv.integer(c.example).number(c.likelihood).flag(c.proxy_made);
      outcome(c.proxy);
      outcome(c.object);
      csv.end_row();
    }
  return csv.str();
}

std::string plan_record_json(const PlanRecord& r) {
  nlohmann::json j;
  j["format_version"] = kPlanRecordFormatVersion;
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
    j["predicted"] = {{"world_T_wrist", formats::pose_json(r.predicted_world_T_wrist)},
                      {"configuration", formats::vector_json(r.predicted_configuration)}};
    formats::GraspPlan plan;
    plan.grasps.push_back(*r.grasp);
    j["plan"] = nlohmann::json::parse(formats::grasp_plan_to_json(plan));
  }
  return j.dump(1) + "\n";
}

namespace {

constexpr std::int64_t kMaxInt = std::numeric_limits<int>::max();

// The optional "verification" and "refinement" objects of a plan record (absent in plans
// kept before they existed: no verification, no refinement).
void parse_choice(const formats::JsonReader& in, const nlohmann::json& j, PlanRecord* r) {
  if (j.contains("verification")) {
    const nlohmann::json& v = in.at(j, "verification", "");
    r->rank = static_cast<int>(in.integer(v, "rank", "verification", 0, kMaxInt));
    r->proxy_tried = static_cast<int>(in.integer(v, "proxy_tried", "verification", 0, kMaxInt));
    r->proxy_lifted = static_cast<int>(in.integer(v, "proxy_lifted", "verification", 0, r->proxy_tried));
    if (r->proxy_tried > 0 && r->rank >= r->proxy_tried)
      in.fail("verification", "rank " + std::to_string(r->rank) + " is not within the " +
                                  std::to_string(r->proxy_tried) + " grasps tried");
  }
  if (j.contains("refinement")) {
    const nlohmann::json& v = in.at(j, "refinement", "");
    r->refine_tried = static_cast<int>(in.integer(v, "refine_tried", "refinement", 0, kMaxInt));
    r->refined = static_cast<int>(in.integer(v, "refined", "refinement", 0, choice::kMaxRefinementVariant));
    if (r->refined > 0 && r->refine_tried == 0)
      in.fail("refinement", "variant " + std::to_string(r->refined) + " of no trials run");
  }
}

// The plan of a record that has one, with its type, example, likelihood and prediction.
void parse_plan(const formats::JsonReader& in, const nlohmann::json& j, PlanRecord* r) {
  r->grasp_type = in.text(j, "grasp_type", "");
  r->example = static_cast<int>(in.integer(j, "example", "", -1, kMaxInt));  // -1: a baseline's grasp
  r->likelihood = in.number(j, "likelihood", "");
  const nlohmann::json& predicted = in.at(j, "predicted", "");
  r->predicted_world_T_wrist = in.pose(in.at(predicted, "world_T_wrist", "predicted"), "predicted.world_T_wrist", 1e-6);
  r->predicted_configuration = in.numbers(in.at(predicted, "configuration", "predicted"), "predicted.configuration");
  const formats::GraspPlan plan = formats::parse_grasp_plan(in.at(j, "plan", "").dump(), in.file());
  if (plan.grasps.size() != 1) in.fail("plan", "holds " + std::to_string(plan.grasps.size()) + " grasps, not 1");
  r->grasp = plan.grasps.front();
}

}  // namespace

PlanRecord parse_plan_record(const std::string& text, const std::string& name) {
  const formats::JsonReader in(name);
  const nlohmann::json j = in.parse(text);
  in.check_format_version(j, kPlanRecordFormatVersion, "plan record");
  PlanRecord r;
  r.object = in.text(j, "object", "");
  r.placement = static_cast<int>(in.integer(j, "placement", "", 0, kMaxInt));
  r.seed = in.unsigned_integer(j, "seed", "");
  r.planner = in.text(j, "planner", "");
  r.grasps = static_cast<std::size_t>(in.unsigned_integer(j, "grasps", ""));
  r.reason = in.text(j, "reason", "");
  parse_choice(in, j, &r);
  if (j.contains("plan")) parse_plan(in, j, &r);
  return r;
}

}  // namespace basin::eval
