#include "basin/eval/records.hpp"

#include <functional>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "basin/choice/refinement.hpp"
#include "basin/core/csv.hpp"

namespace basin::eval {

std::string records_csv(const std::vector<TrialRecord>& records) {
  CsvWriter csv(
      "object,placement,azimuth_deg,shift_x_m,shift_y_m,coverage,cloud_points,grasps,grasp_type,example,likelihood,"
      "success_lift,success_strict,displacement_m,rotation_deg,reason,infer_s,trial_s,held,seat_displacement_m,"
      "seat_rotation_deg,rank,proxy_tried,proxy_lifted,verify_s,refined,refine_tried");
  for (const TrialRecord& r : records) {
    csv.text(r.object).integer(r.placement).number(r.azimuth_deg).number(r.shift_x_m).number(r.shift_y_m);
    csv.number(r.coverage).integer(r.cloud_points).integer(r.grasps).text(r.grasp_type);
    csv.integer_if(r.example >= 0, r.example).number_if(!r.grasp_type.empty(), r.likelihood);
    csv.flag(r.success_lift).flag(r.success_strict).number(r.displacement_m).number(r.rotation_deg).text(r.reason);
    csv.number(r.infer_s).number(r.trial_s).flag(r.held).number(r.seat_displacement_m).number(r.seat_rotation_deg);
    csv.integer(r.rank).integer(r.proxy_tried).integer(r.proxy_lifted).number(r.verify_s);
    csv.integer(r.refined).integer(r.refine_tried).end_row();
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
    formats::GraspPlan plan;
    plan.grasps.push_back(*r.grasp);
    j["plan"] = nlohmann::json::parse(formats::grasp_plan_to_json(plan));
  }
  return j.dump(1) + "\n";
}

namespace {

// The optional "verification" and "refinement" objects of a plan record (absent in plans
// kept before they existed: no verification, no refinement).
void parse_choice(const nlohmann::json& j, PlanRecord* r, const std::function<void(const std::string&)>& bad) {
  if (j.contains("verification")) {
    const nlohmann::json& v = j.at("verification");
    r->rank = v.at("rank").get<int>();
    r->proxy_tried = v.at("proxy_tried").get<int>();
    r->proxy_lifted = v.at("proxy_lifted").get<int>();
    if (r->rank < 0 || r->proxy_tried < 0 || r->proxy_lifted < 0 || r->proxy_lifted > r->proxy_tried ||
        (r->proxy_tried > 0 && r->rank >= r->proxy_tried))
      bad("verification " + v.dump() + " is not a rank within the grasps tried");
  }
  if (j.contains("refinement")) {
    const nlohmann::json& v = j.at("refinement");
    r->refined = v.at("refined").get<int>();
    r->refine_tried = v.at("refine_tried").get<int>();
    if (r->refined < 0 || r->refined > choice::kMaxRefinementVariant || r->refine_tried < 0 ||
        (r->refined > 0 && r->refine_tried == 0))
      bad("refinement " + v.dump() + " is not a variant (0-" + std::to_string(choice::kMaxRefinementVariant) +
          ") of the trials run");
  }
}

// The plan of a record that has one, with its type, example, likelihood and prediction.
void parse_plan(const nlohmann::json& j, const std::string& name, PlanRecord* r,
                const std::function<void(const std::string&)>& bad) {
  r->grasp_type = j.at("grasp_type").get<std::string>();
  r->example = j.at("example").get<int>();
  r->likelihood = j.at("likelihood").get<double>();
  const std::vector<double> w = j.at("predicted").at("world_T_wrist").get<std::vector<double>>();
  const std::vector<double> q = j.at("predicted").at("configuration").get<std::vector<double>>();
  // (JSON holds no NaN, and the parser refuses an overflow such as 1e999: all finite)
  if (w.size() != 7) bad("predicted.world_T_wrist has " + std::to_string(w.size()) + " values, not 7");
  r->predicted_world_T_wrist = Pose(Eigen::Vector3d(w[0], w[1], w[2]), Eigen::Quaterniond(w[3], w[4], w[5], w[6]));
  r->predicted_configuration = Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size()));
  const formats::GraspPlan plan = formats::parse_grasp_plan(j.at("plan").dump(), name);
  if (plan.grasps.size() != 1) bad("plan holds " + std::to_string(plan.grasps.size()) + " grasps, not 1");
  r->grasp = plan.grasps.front();
}

}  // namespace

PlanRecord parse_plan_record(const std::string& text, const std::string& name) {
  const std::function<void(const std::string&)> bad = [&](const std::string& what) {
    throw std::invalid_argument(name + ": " + what);
  };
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
    parse_choice(j, &r, bad);
    if (j.contains("plan")) parse_plan(j, name, &r, bad);
  } catch (const nlohmann::json::exception& e) {
    bad(std::string("not a plan record: ") + e.what());
  }
  return r;
}

}  // namespace basin::eval
