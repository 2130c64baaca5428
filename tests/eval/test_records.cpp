// The experiment's files: results.csv and the kept plans.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "basin/core/error.hpp"
#include "basin/eval/records.hpp"
#include "basin/sim/trial.hpp"

namespace basin::eval {
namespace {

TEST(Records, CsvHasTheDocumentedHeaderAndQuotesReasons) {
  TrialRecord r;
  r.object = "jug";
  r.reason = "moved 0.2 m, then \"dropped\"";
  const std::string csv = records_csv({r});
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "object,placement,azimuth_deg,shift_x_m,shift_y_m,coverage,cloud_points,grasps,grasp_type,example,likelihood,"
            "success_lift,success_strict,displacement_m,rotation_deg,reason,infer_s,trial_s,held,seat_displacement_m,"
            "seat_rotation_deg,rank,proxy_tried,proxy_lifted,verify_s,refined,refine_tried,judged_lift,judged_strict,"
            "judged_held,judged_displacement_m,judged_rotation_deg,judged_reason,judge_s,judge_draw");
  EXPECT_NE(csv.find("\"moved 0.2 m, then \"\"dropped\"\"\""), std::string::npos);
  // the judge's eight columns are empty where it did not run, filled where it did
  EXPECT_EQ(csv.substr(csv.size() - 9), ",,,,,,,,\n");
  r.judged = true;
  r.judged_lift = true;
  r.judged_rotation_deg = 15.5;
  r.judged_reason = "turned 15.5 deg";
  r.judge_s = 1.25;
  r.judge_draw = "friction 0.73 | mass x1.12";
  const std::string judged = records_csv({r});
  const std::string tail = ",1,0,0,0,15.5,turned 15.5 deg,1.25,friction 0.73 | mass x1.12\n";
  ASSERT_GT(judged.size(), tail.size());
  EXPECT_EQ(judged.substr(judged.size() - tail.size()), tail);
}

// A plan record survives its JSON bit for bit (the replay executes exactly the kept plan),
// a record without a plan keeps its reason, and bad content names the file.
TEST(PlanRecord, RoundTripsExactlyAndRefusesBadContent) {
  PlanRecord r;
  r.object = "jug";
  r.placement = 3;
  r.seed = 7;
  r.planner = "inference";
  r.grasps = 10;
  r.grasp_type = "handle";
  r.example = 2;
  r.likelihood = 115.58812345678901;
  r.predicted_world_T_wrist = Pose(Eigen::Vector3d(0.1, -0.2, 0.3),
                                   Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())));
  r.predicted_configuration = Eigen::VectorXd::LinSpaced(19, 0.0, 1.0 / 3.0);
  formats::Grasp g;
  g.type = "handle";
  for (int k = 0; k < 5; ++k) {
    const double t = 0.1 * k + 1e-3 / 3.0;
    g.wrist_trajectory.push_back({t, Pose(Eigen::Vector3d(0.01 * k, 0.02, 0.3 - 0.001 * k / 3.0),
                                          Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * k + 0.05, Eigen::Vector3d::UnitZ())))});
    g.motor.push_back({t, 0.2 * k / 3.0});
  }
  r.grasp = g;
  r.rank = 2;
  r.proxy_tried = 3;
  r.proxy_lifted = 1;
  // The first read renormalises the quaternions (a last-bit change); from then on the record
  // is a fixed point, which is what run_placement executes when it keeps plans.
  const PlanRecord once = parse_plan_record(plan_record_json(r), "p.json");
  const std::string text = plan_record_json(once);
  const PlanRecord back = parse_plan_record(text, "p.json");
  EXPECT_EQ(plan_record_json(back), text);
  g = *once.grasp;
  EXPECT_EQ(back.likelihood, r.likelihood);
  EXPECT_EQ(back.predicted_configuration, r.predicted_configuration);
  EXPECT_EQ(back.rank, 2);
  EXPECT_EQ(back.proxy_tried, 3);
  EXPECT_EQ(back.proxy_lifted, 1);
  EXPECT_EQ(back.refined, 0);
  {  // the local refinement's fields round trip; absent (older records): 0, 0; a variant past 6 is refused
    PlanRecord refined = once;
    refined.refined = 4;
    refined.refine_tried = 11;
    const PlanRecord rb = parse_plan_record(plan_record_json(refined), "r.json");
    EXPECT_EQ(rb.refined, 4);
    EXPECT_EQ(rb.refine_tried, 11);
    nlohmann::json j = nlohmann::json::parse(plan_record_json(refined));
    j.erase("refinement");
    EXPECT_EQ(parse_plan_record(j.dump(), "r.json").refined, 0);
    j["refinement"] = {{"refined", 6}, {"refine_tried", 21}};  // the last move (-z)
    EXPECT_EQ(parse_plan_record(j.dump(), "r.json").refined, 6);
    j["refinement"] = {{"refined", 7}, {"refine_tried", 21}};
    EXPECT_THROW(parse_plan_record(j.dump(), "r.json"), FileError);
    j["refinement"] = {{"refined", -1}, {"refine_tried", 3}};
    EXPECT_THROW(parse_plan_record(j.dump(), "r.json"), FileError);
  }
  // A record kept before the verification existed has none (0, 0, 0); a rank outside the
  // grasps tried is refused, naming the file.
  nlohmann::json old_record = nlohmann::json::parse(text);
  old_record.erase("verification");
  const PlanRecord old_back = parse_plan_record(old_record.dump(), "old.json");
  EXPECT_EQ(old_back.rank, 0);
  EXPECT_EQ(old_back.proxy_tried, 0);
  nlohmann::json bad_rank = nlohmann::json::parse(text);
  bad_rank["verification"]["rank"] = 3;
  try {
    parse_plan_record(bad_rank.dump(), "bad.json");
    FAIL() << "a rank beyond the grasps tried was accepted";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
  }
  ASSERT_TRUE(back.grasp.has_value());
  ASSERT_EQ(back.grasp->wrist_trajectory.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(back.grasp->wrist_trajectory[k].t, g.wrist_trajectory[k].t);
    EXPECT_EQ(back.grasp->wrist_trajectory[k].world_T_wrist.position, g.wrist_trajectory[k].world_T_wrist.position);
    EXPECT_EQ(back.grasp->wrist_trajectory[k].world_T_wrist.rotation.coeffs(),
              g.wrist_trajectory[k].world_T_wrist.rotation.coeffs());
    EXPECT_EQ(back.grasp->motor[k].sigma, g.motor[k].sigma);
  }

  PlanRecord none;
  none.object = "plate";
  none.planner = "inference";
  none.reason = "no reachable grasp found";
  const PlanRecord none_back = parse_plan_record(plan_record_json(none), "n.json");
  EXPECT_FALSE(none_back.grasp.has_value());
  EXPECT_EQ(none_back.reason, "no reachable grasp found");

  auto refused = [](const std::string& text, const std::string& needle) {
    try {
      parse_plan_record(text, "bad.json");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const FileError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  refused("", "empty file");
  refused("[1, 2]", "a plan record must be a JSON object");
  refused("{\"format_version\": 2}", "plan record format_version 2 is not supported");
  refused("{\"format_version\": 1, \"object\": \"jug\"}", "missing field 'placement'");
  refused("{\"format_version\": 1, \"object\": \"jug\", \"placement\": -1}", "placement: expected an integer in [0,");
  const std::string key = "\"world_T_wrist\": [";
  const std::size_t at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  std::string huge = text, short_pose = text;
  huge.replace(at, key.size(), key + "1e999, ");  // 8 values, the first one overflowing
  refused(huge, "1e999");
  short_pose.replace(at, key.size() + text.substr(at + key.size()).find(',') + 1, key);  // the first value dropped
  refused(short_pose, "predicted.world_T_wrist: expected 7 numbers, got 6");
}

}  // namespace
}  // namespace basin::eval
