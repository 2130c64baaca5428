// basin/choice/choice.hpp — the choice after inference: which plan one trial executes.
//
// Inference (infer::infer) ranks grasps; the paper executes the best. choose() runs the steps
// ChoiceOptions turns on (options.hpp), in this order, on one trial's ranking:
//   1. the candidates: the ranked grasps the verification and the audit try (candidate_ranks),
//      each as it would be executed (Execution::executed);
//   2. the verification (verify_top > 0) picks one of them on the proxy guessed from the
//      trial's cloud (choose_on_proxy), else the best grasp stays;
//   3. the audit (audit_top > 0) tries the candidates on the proxy and on the object itself
//      (audit_candidates); it changes nothing;
//   4. the refinement (refine_offset_m > 0) replaces the plan by the neighbour that lifts the
//      proxy most often (refine_on_proxy), and moves the predicted wrist pose with it.
// The proxy is guessed once, when a step first needs it; a cloud no proxy can be made of
// verifies and refines nothing (and the audit's proxy columns say so). Every random draw is
// Execution's streams'; the same inputs give the same choice bit for bit.
#pragma once

#include <cstddef>
#include <vector>

#include "basin/choice/audit.hpp"
#include "basin/choice/options.hpp"
#include "basin/choice/proxy_choice.hpp"
#include "basin/choice/refinement.hpp"
#include "basin/cloud/mesh.hpp"
#include "basin/core/pose.hpp"
#include "basin/hand/hand_model.hpp"
#include "basin/infer/pipeline.hpp"
#include "basin/objects/object.hpp"

namespace basin::choice {

/// The ranked grasps the verification and the audit try, as places in result.grasps: the
/// first max(verify_top, audit_top).
std::vector<std::size_t> candidate_ranks(const infer::InferResult& result, const ChoiceOptions& options);

/// One trial's choice.
struct Choice {
  /// The executed grasp's place in the ranking (0: the best).
  std::size_t rank = 0;
  /// The verification: proxy trials run (one per candidate tried), and whether the executed
  /// grasp lifted the proxy (1, else 0). 0, 0 without verification or without a proxy.
  int proxy_tried = 0;
  int proxy_lifted = 0;
  /// The refinement: the variant executed (refinement_variants' index; 0: the plan itself,
  /// also without refinement) and the proxy trials it ran.
  int refined = 0;
  int refine_tried = 0;
  /// The audit's rows, by candidate (empty without it).
  std::vector<CandidateRecord> candidates;
  /// The plan to execute, with the recorded motor signal, kept (Execution::keep).
  formats::Grasp plan;
  /// The predicted equilibrium's wrist pose: the ranked grasp's, moved as the refinement
  /// moved the plan.
  Pose predicted_world_T_wrist;
  /// Wall times: the verification and the refinement together; the audit.
  double verify_s = 0.0;
  double audit_s = 0.0;
};

/// The choice for one trial (see the header comment): `result` the trial's ranking (not
/// empty), `ranked` its grasps as plans with the recorded motor signal (infer::to_grasp_plan
/// with formats::MotorProfile::kRecorded), `cloud` the trial's cloud, `placed` the object the
/// audit tries the candidates on. Throws std::invalid_argument for invalid options or an
/// empty ranking.
Choice choose(const hand::HandModel& hand, const cloud::PointCloud& cloud, const objects::Object& placed,
              const infer::InferResult& result, const std::vector<formats::Grasp>& ranked, const ChoiceOptions& options,
              const Execution& execution);

}  // namespace basin::choice
