#include "basin/choice/choice.hpp"

#include <algorithm>
#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>

namespace basin::choice {

std::vector<std::size_t> candidate_ranks(const infer::InferResult& result, const ChoiceOptions& options) {
  const std::size_t wanted = static_cast<std::size_t>(std::max(options.verify_top, options.audit_top));
  std::vector<std::size_t> ranks;
  for (std::size_t i = 0; i < result.grasps.size() && ranks.size() < wanted; ++i) ranks.push_back(i);
  return ranks;
}

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// The proxy guessed from the cloud when a step first asks for it (so its time is that step's).
class LazyProxy {
 public:
  LazyProxy(const cloud::PointCloud& cloud, const objects::ProxyOptions& options) : cloud_(cloud), options_(options) {}
  const std::optional<objects::Object>& get() {
    if (!made_) {
      proxy_ = proxy_or_none(cloud_, options_);
      made_ = true;
    }
    return proxy_;
  }

 private:
  const cloud::PointCloud& cloud_;
  const objects::ProxyOptions& options_;
  bool made_ = false;
  std::optional<objects::Object> proxy_;
};

// Step 2: the verification on the candidates (`executed`, at `ranks`); the executed grasp's
// rank (the best when no proxy can be made or none lifted it).
std::size_t verify(const hand::HandModel& hand, LazyProxy& proxy, const std::vector<std::size_t>& ranks,
                   const std::vector<formats::Grasp>& executed, const ChoiceOptions& options, const Execution& execution,
                   Choice* out) {
  if (ranks.empty() || !proxy.get()) return 0;
  const std::size_t n = std::min(executed.size(), static_cast<std::size_t>(options.verify_top));
  const ProxyChoice chosen = choose_on_proxy(hand, *proxy.get(), executed, n, execution.trial);
  out->proxy_tried = chosen.tried;
  out->proxy_lifted = chosen.score;
  return ranks[chosen.index.value_or(0)];
}

// Step 4's prediction: `predicted` moved as the refinement moved `plan`'s final wrist pose to
// `moved`'s (a shift).
Pose moved_prediction(Pose predicted, const formats::Grasp& plan, const formats::Grasp& moved) {
  predicted.position +=
      moved.wrist_trajectory.back().world_T_wrist.position - plan.wrist_trajectory.back().world_T_wrist.position;
  return predicted;
}

// Step 4: the refinement of out->plan on the proxy; out->plan, predicted_world_T_wrist,
// refined and refine_tried as it chose.
void refine(const hand::HandModel& hand, LazyProxy& proxy, const ChoiceOptions& options, const Execution& execution,
            Choice* out) {
  if (!proxy.get()) return;
  Refinement r = refine_on_proxy(hand, *proxy.get(), out->plan, options, execution);
  out->refined = r.index;
  out->refine_tried = r.tried;
  if (r.index == 0) return;
  out->predicted_world_T_wrist = moved_prediction(out->predicted_world_T_wrist, out->plan, r.plan);
  out->plan = execution.kept(r.plan);
}

}  // namespace

Choice choose(const hand::HandModel& hand, const cloud::PointCloud& cloud, const objects::Object& placed,
              const infer::InferResult& result, const std::vector<formats::Grasp>& ranked, const ChoiceOptions& options,
              const Execution& execution) {
  options.validate();
  if (result.grasps.empty() || ranked.size() != result.grasps.size())
    throw std::invalid_argument("choose: " + std::to_string(ranked.size()) + " plans for a ranking of " +
                                std::to_string(result.grasps.size()) + " grasps (at least one expected)");
  const std::vector<std::size_t> ranks = candidate_ranks(result, options);
  std::vector<formats::Grasp> executed;  // the candidates, each as it would be executed
  for (std::size_t i : ranks) executed.push_back(execution.executed(ranked[i]));
  LazyProxy proxy(cloud, options.proxy);
  Choice out;
  if (options.verifies()) {
    const auto t = std::chrono::steady_clock::now();
    out.rank = verify(hand, proxy, ranks, executed, options, execution, &out);
    out.verify_s = seconds_since(t);
  }
  if (options.audits()) {
    const auto t = std::chrono::steady_clock::now();
    out.candidates = audit_candidates(hand, placed, proxy.get(), result, ranks, executed,
                                      static_cast<std::size_t>(options.audit_top), execution.trial);
    out.audit_s = seconds_since(t);
  }
  out.plan = execution.kept(ranked[out.rank]);
  out.predicted_world_T_wrist = result.grasps[out.rank].world_T_wrist;
  if (options.refines()) {
    const auto t = std::chrono::steady_clock::now();
    refine(hand, proxy, options, execution, &out);
    out.verify_s += seconds_since(t);
  }
  return out;
}

}  // namespace basin::choice
