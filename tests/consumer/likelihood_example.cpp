// The grasp likelihood for a cloud: one candidate evaluated, then optimised by Ceres.
#include <cstdio>

#include <basin/cloud/mesh.hpp>
#include <basin/infer/candidates.hpp>
#include <basin/optimizers/ceres_optimizer.hpp>

int main(int argc, char** argv) {  // likelihood_example MODELS.json CLOUD.pcd
  if (argc != 3) return 2;
  const auto hand = basin::hand::HandModel::softhand();
  const auto models = basin::learn::load_models(argv[1]);
  const auto cloud = basin::cloud::load_cloud(argv[2]);
  basin::infer::InferOptions options;
  options.seeds = 100;  // initial candidates per grasp type (10 000 in the paper)
  const basin::infer::CandidateSet candidates(models, cloud, hand, options, basin::Rng(1));
  const basin::infer::GraspProblem& problem = candidates.problem(0);
  const double seed_cost = problem.value(candidates.start(0));  // -log L, Eq. 21
  basin::opt::CeresOptions lbfgs;
  lbfgs.rotation_offset = 3;  // x = (wrist translation, wrist rotation vector, 19 joints)
  const basin::opt::Result result = basin::opt::minimize_ceres(problem, candidates.start(0), lbfgs);
  const basin::infer::RankedGrasp grasp = candidates.grasp(0, result.x);
  std::printf("%s grasp: -log L %.3f at the seed, %.3f after %lld evaluations; wrist at (%.3f, %.3f, %.3f) m\n",
              grasp.type.c_str(), seed_cost, result.final_cost, static_cast<long long>(result.evaluations),
              grasp.world_T_wrist.position.x(), grasp.world_T_wrist.position.y(), grasp.world_T_wrist.position.z());
  return result.final_cost <= seed_cost ? 0 : 1;
}
