#include "basin/choice/audit.hpp"

#include <algorithm>

#include "basin/choice/proxy_choice.hpp"

namespace basin::choice {

namespace {
AuditOutcome audit_outcome(const sim::TrialResult& r) {
  return AuditOutcome{r.success_lift, r.held, r.displacement_m, r.rotation_deg};
}
}  // namespace

std::vector<CandidateRecord> audit_candidates(const hand::HandModel& hand, const objects::Object& placed,
                                              const std::optional<objects::Object>& proxy,
                                              const infer::InferResult& result, const std::vector<std::size_t>& ranks,
                                              const std::vector<formats::Grasp>& executed, std::size_t count,
                                              const sim::TrialOptions& trial) {
  const sim::TrialOptions lift = lift_test(trial);
  std::vector<CandidateRecord> out;
  for (std::size_t i = 0; i < std::min(executed.size(), count); ++i) {
    const infer::RankedGrasp& ranked = result.grasps[ranks[i]];
    CandidateRecord c;
    c.rank = static_cast<int>(ranks[i]);
    c.grasp_type = ranked.type;
    c.example = ranked.example_id;
    c.likelihood = ranked.likelihood();
    c.proxy_made = proxy.has_value();
    if (proxy) c.proxy = audit_outcome(sim::run_trial(hand, *proxy, executed[i], lift));
    c.object = audit_outcome(sim::run_trial(hand, placed, executed[i], lift));
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace basin::choice
