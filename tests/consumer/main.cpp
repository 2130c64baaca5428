// A project outside basin that finds it with find_package(basin) and calls it.
#include <cmath>
#include <cstdio>

#include <basin/core/pose.hpp>
#include <basin/core/version.hpp>
#ifdef HAVE_BASIN_DENSITY
#include <basin/density/kernels.hpp>
#endif
#ifdef HAVE_BASIN_FORMATS
#include <basin/formats/grasp_plan.hpp>
#endif

int main() {
  const basin::Pose a_T_b(Eigen::Vector3d(0.1, 0.2, 0.3),
                          Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ())));
  const basin::Pose round = a_T_b * a_T_b.inverse();
  if (round.position.norm() > 1e-12) return 1;
#ifdef HAVE_BASIN_DENSITY
  const double lc = basin::density::log_c4(200.0);
  if (!std::isfinite(lc)) return 1;
#endif
#ifdef HAVE_BASIN_FORMATS
  const basin::formats::GraspPlan plan = basin::formats::parse_grasp_plan(
      R"({"format_version": 1, "grasps": [{"type": "rim", "motor": [{"t": 0, "sigma": 0}, {"t": 1, "sigma": 1}],
          "wrist_trajectory": [{"t": 0, "position": [0, 0, 0.1], "quaternion": [1, 0, 0, 0]}]}]})");
  if (plan.grasps.size() != 1 || plan.grasps[0].motor_at(0.25) != 0.25) return 1;
#endif
  std::printf("consumer linked basin %s\n", basin::kVersion);
  return 0;
}
