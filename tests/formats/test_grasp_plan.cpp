// Grasp plans: JSON round trip, interpolation, and refusal of bad files.
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "basin/core/error.hpp"
#include "basin/core/io.hpp"
#include "basin/formats/grasp_plan.hpp"
#include "../sim/sim_test_util.hpp"
#include "hostile.hpp"

namespace basin::formats {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_grasp_plan(text, "plan.json");
  } catch (const FileError& e) {
    return e.what();
  }
  return "";
}

TEST(GraspPlan, RoundTripIsExact) {
  GraspPlan plan;
  Grasp g = sim::test::saucepan_handle_grasp();
  g.has_score = true;
  g.score = -12.25;
  g.configuration = Eigen::VectorXd::LinSpaced(3, 0.1, 0.3);
  g.joint_names = {"a", "b", "c"};
  g.comment = "test";
  g.extra.emplace_back("candidate", "{\"rank\":3}");
  plan.grasps.push_back(g);
  plan.grasps.push_back(sim::test::saucepan_handle_grasp(0.12, 0.3));
  const GraspPlan back = parse_grasp_plan(grasp_plan_to_json(plan));
  ASSERT_EQ(back.grasps.size(), 2u);
  const Grasp& b = back.grasps[0];
  EXPECT_EQ(b.type, "handle");
  EXPECT_EQ(b.object, "saucepan");
  EXPECT_TRUE(b.has_score);
  EXPECT_EQ(b.score, -12.25);
  EXPECT_EQ(b.configuration, g.configuration);
  EXPECT_EQ(b.joint_names, g.joint_names);
  EXPECT_EQ(b.comment, "test");
  ASSERT_EQ(b.extra.size(), 1u);
  EXPECT_EQ(b.extra[0].first, "candidate");
  ASSERT_EQ(b.wrist_trajectory.size(), g.wrist_trajectory.size());
  for (std::size_t i = 0; i < g.wrist_trajectory.size(); ++i) {
    EXPECT_EQ(b.wrist_trajectory[i].t, g.wrist_trajectory[i].t);
    EXPECT_EQ(b.wrist_trajectory[i].world_T_wrist.position, g.wrist_trajectory[i].world_T_wrist.position);
    EXPECT_LT(rotation_angle(b.wrist_trajectory[i].world_T_wrist.rotation, g.wrist_trajectory[i].world_T_wrist.rotation), 1e-12);
  }
  EXPECT_EQ(grasp_plan_to_json(back), grasp_plan_to_json(parse_grasp_plan(grasp_plan_to_json(back))));
}

TEST(GraspPlan, Interpolation) {
  Grasp g;
  g.type = "x";
  const Pose a(Eigen::Vector3d(0, 0, 0), Eigen::Quaterniond::Identity());
  const Pose b(Eigen::Vector3d(1, 2, 3), Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ())));
  g.wrist_trajectory = {{1.0, a}, {3.0, b}};
  g.motor = {{0.0, 0.0}, {2.0, 1.0}};
  EXPECT_DOUBLE_EQ(g.duration(), 3.0);
  const Pose mid = g.wrist_at(2.0);
  EXPECT_LT((mid.position - Eigen::Vector3d(0.5, 1.0, 1.5)).norm(), 1e-12);
  EXPECT_NEAR(rotation_angle(mid.rotation, a.rotation), 0.5, 1e-12);
  EXPECT_EQ(g.wrist_at(0.0).position, a.position);  // before the first: the first
  EXPECT_EQ(g.wrist_at(9.0).position, b.position);  // after the last: the last
  EXPECT_DOUBLE_EQ(g.motor_at(0.5), 0.25);
  EXPECT_DOUBLE_EQ(g.motor_at(5.0), 1.0);
}

TEST(GraspPlan, MotorProfileAfterArrivalHoldsOpenThenRamps) {
  // The wrist moves for 0.4 s (waypoints at 0, 0.2, 0.4), then holds (0.6, 0.8, 1.0); the
  // recorded motor rises from the start. After arrival (t = 0.4) the signal is 0 before,
  // then the straight line from 0 at 0.4 to the recorded final value at the end.
  Grasp g;
  g.type = "pinch";
  const Pose end(Eigen::Vector3d(0, 0, 0.1), Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY())));
  for (int k = 0; k <= 5; ++k) {
    const double t = 0.2 * k;
    Pose p = end;
    if (k < 2) p.position.z() += 0.05 * (2 - k);
    g.wrist_trajectory.push_back({t, p});
    g.motor.push_back({t, std::min(1.0, 0.15 * k + 0.1)});
  }
  const double final_sigma = g.motor.back().sigma;
  const Grasp same = with_motor_profile(g, MotorProfile::kRecorded);
  for (std::size_t k = 0; k < g.motor.size(); ++k) EXPECT_EQ(same.motor[k].sigma, g.motor[k].sigma);
  const Grasp late = with_motor_profile(g, MotorProfile::kCloseAfterArrival);
  ASSERT_EQ(late.motor.size(), g.motor.size());
  for (std::size_t k = 0; k < late.motor.size(); ++k) {
    const double t = late.motor[k].t;
    EXPECT_EQ(t, g.motor[k].t);
    const double expected = t < 0.4 - 1e-12 ? 0.0 : final_sigma * (t - 0.4) / (1.0 - 0.4);
    EXPECT_NEAR(late.motor[k].sigma, expected, 1e-12) << "t = " << t;
  }
  EXPECT_EQ(late.motor.back().sigma, final_sigma);
  EXPECT_NO_THROW(late.validate());
  for (int k = 0; k <= 5; ++k) EXPECT_EQ(late.wrist_at(0.2 * k).position, g.wrist_at(0.2 * k).position);
  // A wrist that moves to the very end: open throughout, the final value at the last waypoint.
  Grasp moving = g;
  moving.wrist_trajectory.back().world_T_wrist.position.z() -= 0.01;
  const Grasp m = with_motor_profile(moving, MotorProfile::kCloseAfterArrival);
  for (std::size_t k = 0; k + 1 < m.motor.size(); ++k) EXPECT_EQ(m.motor[k].sigma, 0.0);
  EXPECT_EQ(m.motor.back().sigma, final_sigma);
  // Names.
  EXPECT_EQ(motor_profile_from_string("recorded"), MotorProfile::kRecorded);
  EXPECT_EQ(motor_profile_from_string("after-arrival"), MotorProfile::kCloseAfterArrival);
  EXPECT_STREQ(to_string(MotorProfile::kCloseAfterArrival), "after-arrival");
  EXPECT_THROW(motor_profile_from_string("late"), std::invalid_argument);
  // An invalid grasp is refused.
  Grasp empty;
  EXPECT_THROW(with_motor_profile(empty, MotorProfile::kCloseAfterArrival), std::invalid_argument);
}

TEST(GraspPlan, RefusesBadFiles) {
  const std::string good_grasp =
      R"({"type":"rim","wrist_trajectory":[{"t":0,"position":[0,0,0],"quaternion":[1,0,0,0]}],"motor":[{"t":0,"sigma":0}]})";
  EXPECT_EQ(error_of(R"({"format_version":1,"grasps":[)" + good_grasp + "]}"), "");
  EXPECT_NE(error_of(R"({"format_version":2,"grasps":[]})").find("format_version 2"), std::string::npos);
  EXPECT_NE(error_of(R"({"grasps":[]})").find("format_version"), std::string::npos);
  EXPECT_NE(error_of("not json").find("JSON"), std::string::npos);
  EXPECT_NE(error_of(R"({"format_version":1,"grasps":[{"type":"rim","wrist_trajectory":[{"t":0,"position":[0,0,0],"quaternion":[2,0,0,0]}],"motor":[{"t":0,"sigma":0}]}]})")
                .find("quaternion"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"format_version":1,"grasps":[{"type":"rim","wrist_trajectory":[{"t":0,"position":[0,0,0],"quaternion":[1,0,0,0]}],"motor":[{"t":0,"sigma":1.5}]}]})")
                .find("sigma"),
            std::string::npos);
  const std::string two_times =
      R"({"format_version":1,"grasps":[{"type":"rim","wrist_trajectory":[{"t":1,"position":[0,0,0],"quaternion":[1,0,0,0]},{"t":1,"position":[0,0,0],"quaternion":[1,0,0,0]}],"motor":[{"t":0,"sigma":0}]}]})";
  const std::string e = error_of(two_times);
  EXPECT_NE(e.find("grasps[0]"), std::string::npos) << e;
  EXPECT_NE(e.find("increase"), std::string::npos) << e;
  EXPECT_NE(error_of(R"({"format_version":1,"grasps":[{"type":"rim","motor":[]}]})").find("wrist_trajectory"), std::string::npos);
  EXPECT_THROW(load_grasp_plan("/nonexistent/plan.json"), FileError);
}

// Hostile files: each refused with one line that begins with the file and names the field.
TEST(GraspPlan, RefusesHostileFiles) {
  const std::string dir = formats::test::scratch("plan_hostile");
  const std::string path = dir + "/plan.json";
  const auto load = [](const std::string& p) { load_grasp_plan(p); };
  const std::string grasp =
      R"({"type":"rim","wrist_trajectory":[{"t":0,"position":[0,0,0],"quaternion":[1,0,0,0]}],"motor":[{"t":0,"sigma":0}]})";
  const std::string good = R"({"format_version":1,"grasps":[)" + grasp + "]}";
  auto with = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  write_file_atomic(path, good);
  EXPECT_EQ(load_grasp_plan(path).grasps.size(), 1u);
  formats::test::expect_refused(load, dir + "/missing.json", "no such file");
  formats::test::expect_refused(load, dir, "directory");
  formats::test::expect_text_refused(load, path, "", "empty file");
  formats::test::expect_text_refused(load, path, good.substr(0, good.size() - 3), "not valid JSON");
  formats::test::expect_text_refused(load, path, "[" + good + "]", "must be a JSON object");
  formats::test::expect_text_refused(load, path, with("\"format_version\":1", "\"format_version\":\"1\""), "format_version");
  formats::test::expect_text_refused(load, path, with("\"format_version\":1", "\"format_version\":1.5"), "format_version");
  formats::test::expect_text_refused(load, path, with("\"format_version\":1", "\"format_version\":0"),
                                     "format_version 0 is not supported");
  formats::test::expect_text_refused(load, path, R"({"format_version":1,"grasps":{}})", "grasps");
  formats::test::expect_text_refused(load, path, R"({"format_version":1,"grasps":[3]})", "grasps[0]");
  // NaN is not JSON, and an overflow is refused by the parser.
  formats::test::expect_text_refused(load, path, with("\"sigma\":0", "\"sigma\":NaN"), "not valid JSON");
  formats::test::expect_text_refused(load, path, with("\"position\":[0,0,0]", "\"position\":[0,0,1e999]"), "not valid JSON");
  // Wrong types and sizes.
  formats::test::expect_text_refused(load, path, with("\"position\":[0,0,0]", "\"position\":[0,0]"),
                                     "grasps[0].wrist_trajectory[0].position");
  formats::test::expect_text_refused(load, path, with("\"quaternion\":[1,0,0,0]", "\"quaternion\":[1,0,0]"),
                                     "grasps[0].wrist_trajectory[0].quaternion");
  formats::test::expect_text_refused(load, path, with("{\"t\":0,\"position\"", "{\"t\":\"0\",\"position\""),
                                     "grasps[0].wrist_trajectory[0].t");
  formats::test::expect_text_refused(load, path, with("\"sigma\":0", "\"sigma\":[0]"), "grasps[0].motor[0].sigma");
  formats::test::expect_text_refused(load, path, with("\"type\":\"rim\"", "\"type\":2"), "grasps[0].type");
  formats::test::expect_text_refused(load, path, with("\"type\":\"rim\",", "\"configuration\":[0.1,\"x\"],\"type\":\"rim\","),
                                     "grasps[0].configuration[1]");
  formats::test::expect_text_refused(
      load, path, with("\"type\":\"rim\",", "\"configuration\":[0.1],\"joint_names\":[\"a\",\"b\"],\"type\":\"rim\","),
      "joint_names has 2 names for 1 configuration values");
  formats::test::expect_text_refused(load, path, with("\"motor\":[{\"t\":0,\"sigma\":0}]", "\"motor\":[]"),
                                     "the motor trajectory is empty");
}

// The error of execution: the final wrist pose moves by exactly the error, every waypoint
// keeps its relation to the others, the motor signal is untouched.
TEST(GraspPlan, WristErrorMovesTheWholeTrajectoryRigidlyAboutItsEnd) {
  Grasp g = sim::test::saucepan_handle_grasp();
  Pose mid = g.wrist_trajectory.front().world_T_wrist;
  mid.position += Eigen::Vector3d(0.01, -0.02, 0.03);
  g.wrist_trajectory.insert(g.wrist_trajectory.begin() + 1, WristWaypoint{0.5, mid});
  WristError e;
  e.shift = Eigen::Vector3d(0.0012, -0.0005, 0.0009);
  e.rotation = Eigen::Vector3d(0.01, 0.02, -0.015);
  const Grasp m = with_wrist_error(g, e);
  ASSERT_EQ(m.wrist_trajectory.size(), g.wrist_trajectory.size());
  const Pose& end0 = g.wrist_trajectory.back().world_T_wrist;
  const Pose& end1 = m.wrist_trajectory.back().world_T_wrist;
  EXPECT_LT((end1.position - end0.position - e.shift).norm(), 1e-15);
  const Eigen::AngleAxisd turn(end1.rotation * end0.rotation.conjugate());
  EXPECT_NEAR(turn.angle(), e.rotation.norm(), 1e-12);
  EXPECT_LT((turn.axis() - e.rotation.normalized()).norm(), 1e-9);
  for (std::size_t i = 0; i < g.wrist_trajectory.size(); ++i) {
    EXPECT_EQ(m.wrist_trajectory[i].t, g.wrist_trajectory[i].t);
    // The relation to the final pose is the plan's.
    const Pose a = end0.inverse() * g.wrist_trajectory[i].world_T_wrist;
    const Pose b = end1.inverse() * m.wrist_trajectory[i].world_T_wrist;
    EXPECT_LT((a.position - b.position).norm(), 1e-15);
    EXPECT_LT(a.rotation.angularDistance(b.rotation), 1e-7);
  }
  ASSERT_EQ(m.motor.size(), g.motor.size());
  for (std::size_t i = 0; i < g.motor.size(); ++i) EXPECT_EQ(m.motor[i].sigma, g.motor[i].sigma);
  // No error: the plan as it was (to rounding of the renormalised quaternion).
  const Grasp same = with_wrist_error(g, WristError{});
  for (std::size_t i = 0; i < g.wrist_trajectory.size(); ++i) {
    EXPECT_EQ(same.wrist_trajectory[i].world_T_wrist.position, g.wrist_trajectory[i].world_T_wrist.position);
    EXPECT_LT(same.wrist_trajectory[i].world_T_wrist.rotation.angularDistance(g.wrist_trajectory[i].world_T_wrist.rotation),
              1e-15);
  }
  WristError bad;
  bad.shift.x() = std::nan("");
  EXPECT_THROW(with_wrist_error(g, bad), std::invalid_argument);
}

TEST(GraspPlan, RandomWristErrorHasExactSizesAndSeededUniformDirections) {
  Rng a(7), b(7);
  Eigen::Vector3d shift_sum = Eigen::Vector3d::Zero(), axis_sum = Eigen::Vector3d::Zero();
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    const WristError e = random_wrist_error(0.002, 0.0175, a);
    const WristError f = random_wrist_error(0.002, 0.0175, b);
    ASSERT_EQ(e.shift, f.shift);  // the same seed draws the same error
    ASSERT_EQ(e.rotation, f.rotation);
    ASSERT_NEAR(e.shift.norm(), 0.002, 1e-15);
    ASSERT_NEAR(e.rotation.norm(), 0.0175, 1e-15);
    shift_sum += e.shift.normalized();
    axis_sum += e.rotation.normalized();
  }
  // Uniform directions: the mean unit vector of n draws has norm ~ 1/sqrt(n) = 0.016.
  EXPECT_LT(shift_sum.norm() / n, 0.05);
  EXPECT_LT(axis_sum.norm() / n, 0.05);
  // The draw itself (fixed so that the shipped wrist-error results stay reproducible): the
  // shift's direction is the first three normals stored z, y, x, the rotation's the next three.
  Rng c(11), twin(11);
  const WristError drawn = random_wrist_error(0.003, 0.02, c);
  Eigen::Vector3d s, w;
  s.z() = twin.normal(), s.y() = twin.normal(), s.x() = twin.normal();
  w.z() = twin.normal(), w.y() = twin.normal(), w.x() = twin.normal();
  EXPECT_EQ(drawn.shift, Eigen::Vector3d(0.003 * s.normalized()));
  EXPECT_EQ(drawn.rotation, Eigen::Vector3d(0.02 * w.normalized()));
  const WristError zero = random_wrist_error(0.0, 0.0, a);
  EXPECT_EQ(zero.shift, Eigen::Vector3d::Zero());
  EXPECT_EQ(zero.rotation, Eigen::Vector3d::Zero());
  EXPECT_THROW(random_wrist_error(-0.001, 0.0, a), std::invalid_argument);
  EXPECT_THROW(random_wrist_error(0.001, std::numeric_limits<double>::infinity(), a), std::invalid_argument);
}

}  // namespace
}  // namespace basin::formats
