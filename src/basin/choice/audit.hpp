// basin/choice/audit.hpp — the candidate audit: every candidate's verdict on both bodies.
//
// A diagnostic that changes no choice (ChoiceOptions::audit_top): each of the first ranked
// candidates, as it would be executed, is tried once, lift test only (no disturbances, no
// error of execution), on the proxy guessed from the trial's cloud and on the placed object
// itself. Deciding a choice rule offline needs exactly that (paper/scripts/audit-rules reads
// the rows eval::audit_csv writes).
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "basin/hand/hand_model.hpp"
#include "basin/infer/pipeline.hpp"
#include "basin/objects/object.hpp"
#include "basin/sim/trial.hpp"

namespace basin::choice {

/// One lift-test outcome of the audit: the trial's success_lift, held, and its hold's maximum
/// displacement and rotation (NaN where the hold was not reached).
struct AuditOutcome {
  bool lift = false;
  bool held = false;
  double displacement_m = std::numeric_limits<double>::quiet_NaN();
  double rotation_deg = std::numeric_limits<double>::quiet_NaN();
};

/// One ranked grasp of a trial as the audit tried it.
struct CandidateRecord {
  int rank = 0;                 ///< its place in the ranking (0: the best)
  std::string grasp_type;
  int example = -1;
  double likelihood = 0.0;      ///< Eq. 24
  bool proxy_made = false;      ///< false: the cloud made no proxy (proxy is then all false/NaN)
  AuditOutcome proxy;           ///< on the proxy guessed from the cloud
  AuditOutcome object;          ///< on the placed object itself
};

/// The audit of the first `count` of `executed` (the candidates as they would be executed,
/// result.grasps[ranks[i]] the ranked grasp of executed[i]): each tried once under `trial`'s
/// lift test (lift_test) on `proxy` (if there is one) and on `placed`, in order.
std::vector<CandidateRecord> audit_candidates(const hand::HandModel& hand, const objects::Object& placed,
                                              const std::optional<objects::Object>& proxy,
                                              const infer::InferResult& result, const std::vector<std::size_t>& ranks,
                                              const std::vector<formats::Grasp>& executed, std::size_t count,
                                              const sim::TrialOptions& trial);

}  // namespace basin::choice
