// The choice after inference inside the experiment: the verification, the audit and the
// refinement, each against the same trials without it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "basin/choice/choice.hpp"
#include "basin/eval/experiment.hpp"
#include "basin/eval/records.hpp"
#include "basin/learn/learner.hpp"
#include "basin/objects/proxy.hpp"
#include "basin/sim/trial.hpp"
#include "experiment_fixtures.hpp"

namespace basin::eval {
namespace {

// The verification step (choice.verify_top): the executed grasp is the first of the ranked grasps
// that lifts the proxy guessed from the trial's cloud, else the best. Checked against the
// same trials without it (inference is the same, so the ranking is) and against the proxy
// rebuilt here from the trial's own cloud: the executed grasp lifts it when the record says
// so, and the unverified best does not when a lower-ranked grasp was chosen. The proxy is
// made with another areal density than the default (choice::ChoiceOptions::proxy), so the
// bit-for-bit agreement of the audit's proxy column with the body rebuilt here also shows that
// the verification and the audit build their proxy with the options given.
TEST(Evaluate, VerificationExecutesTheFirstGraspThatLiftsTheProxy) {
  const hand::HandModel hand = hand::HandModel::softhand();
  EvaluationOptions o = small_inference_options(3);
  o.infer.top = 4;
  const learn::GraspModels models = learn::learn_models(std::string(BASIN_DATA_DIR) + "/demos", hand);
  const std::vector<objects::Object> objs = {objects::make_object("tumbler")};
  std::vector<TrialDetail> plain_detail, verified_detail;
  const std::vector<TrialRecord> plain =
      evaluate(models, hand, objs, o, {}, [&](const TrialRecord&, const TrialDetail& d) { plain_detail.push_back(d); });
  o.choice.verify_top = 3;
  o.choice.proxy.areal_density = 0.8 * objects::kDevArealDensity;
  o.choice.audit_top = 3;  // the candidate audit rides along: it must change nothing and agree with the choice
  const std::vector<TrialRecord> verified =
      evaluate(models, hand, objs, o, {}, [&](const TrialRecord&, const TrialDetail& d) { verified_detail.push_back(d); });
  ASSERT_EQ(verified.size(), 3u);
  sim::TrialOptions lift = o.trial;
  lift.record_interval = 0.0;
  int moved_down = 0;
  EXPECT_TRUE(plain[0].candidates.empty());
  for (std::size_t i = 0; i < verified.size(); ++i) {
    const TrialRecord &p = plain[i], &v = verified[i];
    SCOPED_TRACE(v.object + " placement " + std::to_string(v.placement));
    ASSERT_FALSE(v.grasp_type.empty());
    EXPECT_EQ(p.rank, 0);
    EXPECT_EQ(p.proxy_tried, 0);
    EXPECT_EQ(v.grasps, p.grasps);
    ASSERT_GE(v.proxy_tried, 1);
    EXPECT_LE(v.proxy_tried, 3);
    if (v.proxy_lifted) {
      EXPECT_EQ(v.rank, v.proxy_tried - 1);  // it stops at the first that lifts
    } else {
      EXPECT_EQ(v.rank, 0);
      EXPECT_EQ(v.proxy_tried, std::min<int>(3, static_cast<int>(v.grasps)));
    }
    const objects::Object proxy = objects::proxy_from_cloud(verified_detail[i].cloud, o.choice.proxy);
    EXPECT_NE(proxy.mass_kg, objects::proxy_from_cloud(verified_detail[i].cloud).mass_kg);
    const sim::TrialResult on_proxy = sim::run_trial(hand, proxy, verified_detail[i].grasp, lift);
    EXPECT_EQ(on_proxy.success_lift, v.proxy_lifted == 1);
    // The audit: one row per ranked grasp (up to 3); the first-lift rule on its proxy column
    // is the verification's choice; its object column at the executed rank is the executed
    // trial itself (this fixture's trial has no disturbances), to the bit.
    ASSERT_EQ(v.candidates.size(), std::min<std::size_t>(3, v.grasps));
    int first_lift = -1;
    for (std::size_t r = 0; r < v.candidates.size(); ++r) {
      const choice::CandidateRecord& c = v.candidates[r];
      EXPECT_EQ(c.rank, static_cast<int>(r));
      EXPECT_TRUE(c.proxy_made);
      if (c.proxy.lift && first_lift < 0) first_lift = c.rank;
    }
    EXPECT_EQ(first_lift < 0 ? 0 : first_lift, v.rank);
    EXPECT_EQ(first_lift >= 0, v.proxy_lifted == 1);
    const choice::CandidateRecord& executed = v.candidates[static_cast<std::size_t>(v.rank)];
    EXPECT_EQ(executed.grasp_type, v.grasp_type);
    EXPECT_EQ(executed.likelihood, v.likelihood);
    EXPECT_EQ(executed.object.lift, v.success_lift);
    EXPECT_EQ(executed.object.held, v.held);
    if (std::isfinite(v.displacement_m)) {
      EXPECT_EQ(executed.object.displacement_m, v.displacement_m);
    }
    // its proxy column against the proxy rebuilt here from the cloud (an independent run)
    EXPECT_EQ(executed.proxy.lift, on_proxy.success_lift);
    if (std::isfinite(on_proxy.displacement_m)) {
      EXPECT_EQ(executed.proxy.displacement_m, on_proxy.displacement_m);
    }
    if (v.rank == 0) {
      EXPECT_EQ(v.likelihood, p.likelihood);
      EXPECT_EQ(v.success_lift, p.success_lift);  // the same grasp, executed the same way
    } else {
      ++moved_down;
      EXPECT_LE(v.likelihood, p.likelihood);
      EXPECT_FALSE(sim::run_trial(hand, proxy, plain_detail[i].grasp, lift).success_lift);
    }
  }
  EXPECT_GE(moved_down, 1) << "no trial of this fixture chose below the best: the choice is not exercised";
  // audit.csv: a header and one row per candidate, the executed one marked
  const std::string csv = audit_csv(verified);
  std::size_t rows = 0, marked = 0;
  for (const TrialRecord& v : verified) rows += v.candidates.size();
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "object,placement,rank,executed,grasp_type,example,likelihood,proxy_made,proxy_lift,proxy_held,"
                  "proxy_displacement_m,proxy_rotation_deg,object_lift,object_held,object_displacement_m,"
                  "object_rotation_deg");
  std::size_t n = 0;
  while (std::getline(lines, line)) {
    ++n;
    std::vector<std::string> cells;
    std::stringstream cs(line);
    for (std::string c; std::getline(cs, c, ',');) cells.push_back(c);
    if (cells.size() > 3 && cells[3] == "1") ++marked;
  }
  EXPECT_EQ(n, rows);
  EXPECT_EQ(marked, verified.size());
  o.choice.audit_top = -1;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.choice.audit_top = 2;
  o.planner = Planner::kRandom;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.planner = Planner::kInference;
  o.replay_plans = "plans";
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.replay_plans.clear();
  o.choice.audit_top = 0;
  o.choice.verify_top = -1;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

// The local refinement (choice.refine_offset_m) executes the first of the seven variants that lifts
// the proxy (no errors: the choice is choose_on_proxy's first-lift), else the plan itself.
// Checked against the same trials without it (same inference) and against each variant run
// here on the proxy rebuilt from the trial's cloud; the refined plan is the one kept by
// plans_out, and its replay reproduces the trial.
TEST(Evaluate, RefinementExecutesTheFirstVariantThatLiftsTheProxy) {
  const hand::HandModel hand = hand::HandModel::softhand();
  EvaluationOptions o = small_inference_options(3);
  o.infer.top = 4;
  const learn::GraspModels models = learn::learn_models(std::string(BASIN_DATA_DIR) + "/demos", hand);
  const std::vector<objects::Object> objs = {objects::make_object("tumbler")};
  std::vector<TrialDetail> plain_detail, refined_detail;
  const std::vector<TrialRecord> plain =
      evaluate(models, hand, objs, o, {}, [&](const TrialRecord&, const TrialDetail& d) { plain_detail.push_back(d); });
  o.choice.refine_offset_m = 0.01;
  o.choice.refine.errors = 0;
  const std::string kept = ::testing::TempDir() + "basin_refine_plans";
  std::filesystem::remove_all(kept);
  std::filesystem::create_directories(kept);
  o.plans_out = kept;
  const std::vector<TrialRecord> refined =
      evaluate(models, hand, objs, o, {}, [&](const TrialRecord&, const TrialDetail& d) { refined_detail.push_back(d); });
  ASSERT_EQ(refined.size(), 3u);
  sim::TrialOptions lift = o.trial;
  lift.record_interval = 0.0;
  int moved = 0;
  for (std::size_t i = 0; i < refined.size(); ++i) {
    const TrialRecord &p = plain[i], &r = refined[i];
    SCOPED_TRACE(r.object + " placement " + std::to_string(r.placement));
    ASSERT_FALSE(r.grasp_type.empty());
    EXPECT_EQ(r.likelihood, p.likelihood);  // the same grasp, refined
    EXPECT_EQ(p.refined, 0);
    EXPECT_EQ(p.refine_tried, 0);
    const objects::Object proxy = objects::proxy_from_cloud(refined_detail[i].cloud);
    // the plan as plans_out keeps it (quaternions renormalised by the JSON round trip), as the run refines it
    formats::GraspPlan one;
    one.grasps.push_back(plain_detail[i].grasp);
    const formats::Grasp as_kept = formats::parse_grasp_plan(formats::grasp_plan_to_json(one), "plan").grasps.front();
    const std::vector<formats::Grasp> variants = choice::refinement_variants(as_kept, o.choice.refine_offset_m);
    int first = -1, tried = 0;
    for (std::size_t k = 0; k < variants.size() && first < 0; ++k) {
      ++tried;
      if (sim::run_trial(hand, proxy, variants[k], lift).success_lift) first = static_cast<int>(k);
    }
    EXPECT_EQ(r.refined, std::max(first, 0));
    EXPECT_EQ(r.refine_tried, tried);
    // the executed plan is that variant: the final wrist moved by the variant's vector
    const Eigen::Vector3d executed = refined_detail[i].grasp.wrist_trajectory.back().world_T_wrist.position;
    EXPECT_LT((executed - variants[static_cast<std::size_t>(r.refined)].wrist_trajectory.back().world_T_wrist.position).norm(),
              1e-12);
    EXPECT_LT((refined_detail[i].world_T_wrist.position - plain_detail[i].world_T_wrist.position -
               (executed - plain_detail[i].grasp.wrist_trajectory.back().world_T_wrist.position)).norm(),
              1e-12);  // the predicted equilibrium moved with it
    if (r.refined == 0) {
      EXPECT_EQ(r.success_lift, p.success_lift);
    } else {
      ++moved;
    }
  }
  EXPECT_GE(moved, 1) << "no trial of this fixture refined its plan: the choice is not exercised";
  // the kept plans are the refined ones: a replay executes them to the same verdicts
  EvaluationOptions replay = o;
  replay.plans_out.clear();
  replay.replay_plans = kept;
  const std::vector<TrialRecord> again = evaluate(models, hand, objs, replay);
  ASSERT_EQ(again.size(), refined.size());
  for (std::size_t i = 0; i < again.size(); ++i) {
    EXPECT_EQ(again[i].refined, refined[i].refined);
    EXPECT_EQ(again[i].refine_tried, refined[i].refine_tried);
    EXPECT_EQ(again[i].success_lift, refined[i].success_lift);
    EXPECT_EQ(again[i].displacement_m, refined[i].displacement_m);
  }
  std::filesystem::remove_all(kept);
  EvaluationOptions bad = o;
  bad.choice.refine_offset_m = -1.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad.choice.refine_offset_m = 0.01;
  bad.planner = Planner::kRandom;
  bad.plans_out.clear();
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

// The randomised judge (EvaluationOptions::judge): a second trial of the executed plan under a
// draw of its own. The planner's trials (the verification on the proxy) and the nominal trial
// are the same bits with the judge off, on, or on with other ranges; the judge's columns are
// filled only when it runs, repeat with the seed, and move with its ranges.
TEST(Evaluate, TheJudgeDrawsItsOwnTrialAndThePlannerNeverSeesIt) {
  const hand::HandModel hand = hand::HandModel::softhand();
  EvaluationOptions o = small_inference_options(2);
  o.choice.verify_top = 2;
  const learn::GraspModels models = learn::learn_models(std::string(BASIN_DATA_DIR) + "/demos", hand);
  const std::vector<objects::Object> objs = {objects::make_object("tumbler")};
  const std::vector<TrialRecord> off = evaluate(models, hand, objs, o, {});
  o.judge = true;
  const std::vector<TrialRecord> on = evaluate(models, hand, objs, o, {});
  const std::vector<TrialRecord> again = evaluate(models, hand, objs, o, {});
  o.judge_ranges.friction_min = 0.2;
  o.judge_ranges.friction_max = 0.3;
  o.judge_ranges.mass_fraction = 0.5;
  const std::vector<TrialRecord> slippery = evaluate(models, hand, objs, o, {});
  ASSERT_EQ(off.size(), 2u);
  for (std::size_t i = 0; i < off.size(); ++i) {
    SCOPED_TRACE("placement " + std::to_string(i));
    ASSERT_FALSE(off[i].grasp_type.empty());
    EXPECT_FALSE(off[i].judged);
    EXPECT_TRUE(off[i].judge_draw.empty());
    for (const std::vector<TrialRecord>* run : {&on, &again, &slippery}) {
      const TrialRecord& r = (*run)[i];
      EXPECT_TRUE(r.judged);
      EXPECT_EQ(r.grasp_type, off[i].grasp_type);
      EXPECT_EQ(r.likelihood, off[i].likelihood);
      EXPECT_EQ(r.rank, off[i].rank);
      EXPECT_EQ(r.proxy_tried, off[i].proxy_tried);
      EXPECT_EQ(r.proxy_lifted, off[i].proxy_lifted);
      EXPECT_EQ(r.refined, off[i].refined);
      EXPECT_EQ(r.success_lift, off[i].success_lift);
      EXPECT_EQ(r.success_strict, off[i].success_strict);
      EXPECT_EQ(r.displacement_m, off[i].displacement_m);
      EXPECT_EQ(r.rotation_deg, off[i].rotation_deg);
    }
    EXPECT_EQ(again[i].judge_draw, on[i].judge_draw);
    EXPECT_EQ(again[i].judged_lift, on[i].judged_lift);
    EXPECT_EQ(again[i].judged_displacement_m, on[i].judged_displacement_m);
    EXPECT_EQ(again[i].judged_rotation_deg, on[i].judged_rotation_deg);
    EXPECT_NE(slippery[i].judge_draw, on[i].judge_draw);
    EXPECT_NE(slippery[i].judged_displacement_m, on[i].judged_displacement_m);
    EXPECT_EQ(on[i].judge_draw.rfind("friction ", 0), 0u) << on[i].judge_draw;
    EXPECT_EQ(on[i].judge_draw.find_first_of(",;"), std::string::npos) << on[i].judge_draw;
  }
  EXPECT_NE(on[0].judge_draw, on[1].judge_draw);  // each placement its own draw
}

}  // namespace
}  // namespace basin::eval
