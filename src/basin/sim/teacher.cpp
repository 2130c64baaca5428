// The scripted teacher. See teacher.hpp.
#include "basin/sim/teacher.hpp"

#include "basin/core/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Geometry>

#include "basin/cloud/features.hpp"
#include "basin/cloud/sensor.hpp"
#include "basin/hand/kinematics.hpp"

namespace basin::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
double deg(double d) { return d * kPi / 180.0; }

// The catalogue colander's lip: the flat rim ring r ∈ [0.105, 0.12] at z ≈ 0.0953 (top).
constexpr double kLipRadius = 0.1125, kLipHeight = 0.0953;

/// A lip hook: the lip lies across the fingers at hand point (px, 0, pz). inward: the
/// fingers point towards the axis (rim grasp); else outwards (pinch). alpha tilts the
/// finger direction below the horizontal; beta then turns the hand about its palm normal
/// (hand x), so that the lip crosses the hand along (0, cos beta, sin beta): for beta > 0
/// in a pinch the thumb's side (+y) lies over the bowl, the fingers beyond the lip.
Pose lip_hook(bool inward, double phi, double alpha, double px, double pz, double beta = 0.0) {
  const Eigen::Vector3d er(std::cos(phi), std::sin(phi), 0.0), ez = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d rr = inward ? Eigen::Vector3d(-er) : er;
  const Eigen::Vector3d z = rr * std::cos(alpha) - ez * std::sin(alpha);
  const Eigen::Vector3d x = -ez * std::cos(alpha) - rr * std::sin(alpha);
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(2) = z;
  r.col(1) = z.cross(x);
  r = r * Eigen::AngleAxisd(-beta, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d lip = kLipRadius * er + Eigen::Vector3d(0, 0, kLipHeight);
  return Pose(lip - r * Eigen::Vector3d(px, 0, pz), Eigen::Quaterniond(r));
}

/// A power grasp of the catalogue saucepan's handle, `s` m along its straight part (which
/// leaves the bend at (0.1235, 0, 0.08) rising 12° along +x), rolled by `roll` about it:
/// the handle lies across the fingers at hand point (0.025, 0, 0.20), the palm onto it.
Pose handle_grasp(double s, double roll, Eigen::Vector3d& approach) {
  const double rise = deg(12.0);
  const Eigen::Vector3d u(std::cos(rise), 0, std::sin(rise)), n(-std::sin(rise), 0, std::cos(rise));
  const Eigen::Vector3d centre = Eigen::Vector3d(0.0885 + 0.035, 0, 0.08) + s * u;
  Eigen::Matrix3d r;
  r.col(0) = -n;
  r.col(1) = u;
  r.col(2) = r.col(0).cross(r.col(1));
  r = Eigen::AngleAxisd(roll, u).toRotationMatrix() * r;
  approach = -r.col(0);
  return Pose(centre - r * Eigen::Vector3d(0.025, 0, 0.20), Eigen::Quaterniond(r));
}

double jaccard(const std::set<std::string>& a, const std::set<std::string>& b) {
  if (a.empty() && b.empty()) return 1.0;
  std::size_t common = 0;
  for (const std::string& s : a) common += b.count(s);
  return static_cast<double>(common) / static_cast<double>(a.size() + b.size() - common);
}

std::set<std::string> contact_set(const hand::HandModel& hand, const std::vector<int>& per_link) {
  std::set<std::string> out;
  for (int l = 0; l < hand.num_links(); ++l)
    if (per_link[static_cast<std::size_t>(l)] > 0) out.insert(hand.link(l).name);
  return out;
}

/// A unit vector turned away from `dir` by `angle` about a random perpendicular axis.
Eigen::Vector3d perturb_direction(const Eigen::Vector3d& dir, double angle, Rng& rng) {
  Eigen::Vector3d v = rng.normal_vector<3>();
  v -= v.dot(dir) * dir;
  if (v.norm() < 1e-9) v = dir.unitOrthogonal();
  return Eigen::AngleAxisd(angle, v.normalized()) * dir;
}

/// Resamples the reach (samples up to the equilibrium) to n waypoints evenly in time.
formats::DemoTrajectory resample(const TrialResult& r, int n) {
  struct S {
    double t;
    Pose w;
    Eigen::VectorXd q;
    double m;
  };
  std::vector<S> s;
  const double t_eq = r.equilibrium.t;
  for (const TrialSample& x : r.trajectory)
    if (x.t < t_eq - 1e-9) s.push_back({x.t, x.world_T_wrist, x.configuration, x.motor});
  s.push_back({t_eq, r.equilibrium.world_T_wrist, r.equilibrium.configuration, r.equilibrium.motor});
  formats::DemoTrajectory out;
  const Pose final_T_world = r.equilibrium.world_T_wrist.inverse();
  std::size_t j = 0;
  for (int k = 0; k < n; ++k) {
    const double t = (k == n - 1) ? t_eq : t_eq * k / (n - 1);
    while (j + 1 < s.size() && s[j + 1].t <= t) ++j;
    Pose w;
    Eigen::VectorXd q;
    double m;
    if (j + 1 >= s.size() || s[j].t >= t) {
      w = s[j].w;
      q = s[j].q;
      m = s[j].m;
    } else {
      const double a = (t - s[j].t) / (s[j + 1].t - s[j].t);
      w = Pose((1 - a) * s[j].w.position + a * s[j + 1].w.position, s[j].w.rotation.slerp(a, s[j + 1].w.rotation).normalized());
      q = (1 - a) * s[j].q + a * s[j + 1].q;
      m = (1 - a) * s[j].m + a * s[j + 1].m;
    }
    out.t.push_back(t);
    out.world_T_wrist.push_back(w);
    out.final_T_wrist.push_back(final_T_world * w);
    out.configuration.push_back(q);
    out.motor.push_back(m);
  }
  out.displacement_m = r.displacement_m;
  out.rotation_deg = r.rotation_deg;
  return out;
}

}  // namespace

void TeacherOptions::validate() const {
  if (trajectories < 1) throw std::invalid_argument("TeacherOptions: trajectories must be >= 1");
  if (max_tries < 0) throw std::invalid_argument("TeacherOptions: max_tries must be >= 0");
  if (waypoints < 2) throw std::invalid_argument("TeacherOptions: waypoints must be >= 2");
  if (!(approach_distance > 0.0)) throw std::invalid_argument("TeacherOptions: approach_distance must be > 0");
  if (!(approach_duration > 0.0)) throw std::invalid_argument("TeacherOptions: approach_duration must be > 0");
  if (!(direction_noise_deg >= 0.0) || !(rotation_noise_deg >= 0.0))
    throw std::invalid_argument("TeacherOptions: noise angles must be >= 0");
  if (!(min_contact_overlap >= 0.0 && min_contact_overlap <= 1.0))
    throw std::invalid_argument("TeacherOptions: min_contact_overlap must be in [0, 1]");
  if (!(max_configuration_difference > 0.0)) throw std::invalid_argument("TeacherOptions: max_configuration_difference must be > 0");
  if (threads < 1) throw std::invalid_argument("TeacherOptions: threads must be >= 1");
  if (re_aims < 0) throw std::invalid_argument("TeacherOptions: re_aims must be >= 0");
  if (cloud_views < 1) throw std::invalid_argument("TeacherOptions: cloud_views must be >= 1");
  if (!(cloud_voxel >= 0.0)) throw std::invalid_argument("TeacherOptions: cloud_voxel must be >= 0");
  if (trial.record_interval <= 0.0) throw std::invalid_argument("TeacherOptions: trial.record_interval must be > 0");
  trial.validate();
}

std::vector<TeacherTarget> teacher_targets() {
  std::vector<TeacherTarget> out;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  struct Lip {
    double phi, alpha, px, pz, beta;
  };
  const Lip rim[3] = {{90, 0, 0.025, 0.19, 0}, {150, 30, 0.025, 0.19, 0}, {270, 0, 0.025, 0.19, 0}};
  // Pinch: turned 50° about the palm normal, so that the lip crosses the hand diagonally, the
  // thumb over the bowl and the four fingers beyond the lip (see the header comment).
  const Lip pinch[3] = {{60, 10, 0.03, 0.175, 50}, {210, 10, 0.035, 0.175, 50}, {300, 10, 0.035, 0.175, 50}};
  for (int i = 0; i < 3; ++i)
    out.push_back({"rim", i, "colander", lip_hook(true, deg(rim[i].phi), deg(rim[i].alpha), rim[i].px, rim[i].pz), up});
  for (int i = 0; i < 3; ++i)
    out.push_back({"pinch", i, "colander",
                   lip_hook(false, deg(pinch[i].phi), deg(pinch[i].alpha), pinch[i].px, pinch[i].pz, deg(pinch[i].beta)), up});
  const double s[3] = {0.06, 0.09, 0.12}, roll[3] = {0.0, 15.0, -15.0};
  for (int i = 0; i < 3; ++i) {
    TeacherTarget t{"handle", i, "saucepan", Pose(), up};
    t.world_T_wrist = handle_grasp(s[i], deg(roll[i]), t.approach_direction);
    out.push_back(t);
  }
  return out;
}

std::vector<TeacherTarget> target_variants(const TeacherTarget& target) {
  // Offsets of the wrist in its own frame: along the fingers (z) and the palm normal (x).
  const Eigen::Vector3d nudges[5] = {{0, 0, 0}, {0, 0, 0.01}, {0, 0, -0.01}, {0.005, 0, 0}, {-0.005, 0, 0}};
  std::vector<TeacherTarget> out;
  for (const Eigen::Vector3d& d : nudges) {
    TeacherTarget t = target;
    t.world_T_wrist = target.world_T_wrist * Pose(d, Eigen::Quaterniond::Identity());
    out.push_back(t);
  }
  return out;
}

formats::Grasp reach_grasp(const TeacherTarget& target, double distance, double duration, double sigma_end) {
  formats::Grasp g;
  g.type = target.type;
  g.object = target.object;
  Pose start = target.world_T_wrist;
  start.position += distance * target.approach_direction.normalized();
  g.wrist_trajectory = {{0.0, start}, {duration, target.world_T_wrist}};
  g.motor = {{0.0, 0.0}, {0.7 * duration, 0.0}, {duration, sigma_end}};
  return g;
}

RimSides rim_sides(const hand::HandModel& hand, const Pose& object_T_wrist, const Eigen::VectorXd& q) {
  if (q.size() != hand.num_dofs()) throw std::invalid_argument("rim_sides: configuration has the wrong size");
  hand::HandData data(hand);
  hand::forward_kinematics(hand, data, object_T_wrist, hand.clamp(q));
  hand::update_geometry(hand, data);
  auto radius = [&](const char* name) {
    const int l = hand.find_link(name);
    if (l < 0) throw std::invalid_argument(std::string("rim_sides: the hand has no link ") + name);
    const auto b = static_cast<std::size_t>(l);
    const Eigen::Vector3d p = data.shape_begin[b] < data.shape_begin[b + 1]
                                  ? data.shapes[static_cast<std::size_t>(data.shape_begin[b])].world_p_shape
                                  : data.world_T_link[b].position;
    return std::hypot(p.x(), p.y());
  };
  RimSides out;
  out.thumb_radius = radius("thumb_distal");
  for (const char* f : {"index_distal", "middle_distal", "ring_distal", "little_distal"}) out.finger_radius.push_back(radius(f));
  return out;
}

bool rim_sides_ok(const std::string& type, const RimSides& sides, std::string* why) {
  const bool pinch = type == "pinch";
  if (!pinch && type != "rim") return true;
  static const char* const kFingers[4] = {"index", "middle", "ring", "little"};
  auto fail = [&](const std::string& s) {
    if (why) *why = s;
    return false;
  };
  char buf[96];
  const bool thumb_inside = sides.thumb_radius < kColanderRimInnerRadius;
  const bool thumb_outside = sides.thumb_radius > kColanderRimOuterRadius;
  if (pinch ? !thumb_inside : !thumb_outside) {
    std::snprintf(buf, sizeof buf, "thumb_distal at r = %.4f m is not %s", sides.thumb_radius, pinch ? "inside" : "outside");
    return fail(buf);
  }
  for (std::size_t k = 0; k < sides.finger_radius.size() && k < 4; ++k) {
    const double r = sides.finger_radius[k];
    if (pinch ? !(r > kColanderRimOuterRadius) : !(r < kColanderRimInnerRadius)) {
      std::snprintf(buf, sizeof buf, "%s_distal at r = %.4f m is not %s", kFingers[k], r, pinch ? "outside" : "inside");
      return fail(buf);
    }
  }
  return true;
}

namespace {
/// The side rule at a trial's equilibrium (true for an invalid one: the lift test decides).
bool equilibrium_sides_ok(const hand::HandModel& hand, const std::string& type, const EquilibriumState& eq, std::string* why) {
  if (!eq.valid) return true;
  return rim_sides_ok(type, rim_sides(hand, eq.world_T_object.inverse() * eq.world_T_wrist, eq.configuration), why);
}
}  // namespace

bool equilibrium_matches(const TeacherOptions& options, const hand::HandModel& hand, const formats::DemoExample& example,
                         const EquilibriumState& eq) {
  if (!eq.valid || eq.configuration.size() != example.configuration.size()) return false;
  std::set<std::string> a;
  for (const auto& [name, n] : example.contacts)
    if (n > 0) a.insert(name);
  if (jaccard(a, contact_set(hand, eq.contacts_per_link)) < options.min_contact_overlap) return false;
  return (eq.configuration - example.configuration).cwiseAbs().maxCoeff() <= options.max_configuration_difference;
}

namespace {

// demonstrate_example's state and steps: the target, the reach accepted so far (`chosen`, its
// trial `nominal`) and the example being filled.
struct Demonstration {
  const hand::HandModel& hand;
  const objects::Object& object;
  const TeacherTarget& target;
  const TeacherOptions& options;
  Rng& rng;
  const Progress& progress;
  std::string name;  // "type index", each progress line's start
  formats::DemoExample ex;
  TeacherTarget chosen;
  TrialResult nominal;

  Demonstration(const hand::HandModel& h, const objects::Object& o, const TeacherTarget& t, const TeacherOptions& opt, Rng& r,
                const Progress& p)
      : hand(h), object(o), target(t), options(opt), rng(r), progress(p), name(t.type + " " + std::to_string(t.index)) {
    ex.type = target.type;
    ex.index = target.index;
    ex.object = object.name;
    ex.world_T_object_rest = object.table_T_object;
  }

  void say(const std::string& s) const {
    if (progress) progress(s);
  }

  // The nominal reach onto `aim`.
  TrialResult reach(const TeacherTarget& aim) const {
    return run_trial(hand, object, reach_grasp(aim, options.approach_distance, options.approach_duration), options.trial);
  }

  // The example: the nominal reach onto the target, or its first passing variant; false when
  // none passes.
  bool choose_variant() {
    bool found = false;
    int tried = 0;
    for (const TeacherTarget& v : target_variants(target)) {
      ++tried;
      nominal = reach(v);
      std::string side;
      const bool sides = nominal.success_lift && equilibrium_sides_ok(hand, target.type, nominal.equilibrium, &side);
      say(name + ": target variant " + std::to_string(tried) + ": " +
          (nominal.success_lift ? (sides ? "holds" : "holds, but " + side) : nominal.reason));
      if (nominal.success_lift && nominal.equilibrium.valid && sides) {
        chosen = v;
        found = true;
        break;
      }
    }
    ex.tried = tried;
    return found;
  }

  // Re-aiming (header comment): arrive where the last accepted reach's grasp ended.
  void re_aim() {
    double motion = object_motion_m(object, object.table_T_object, nominal.equilibrium.world_T_object);
    for (int k = 0; k < options.re_aims; ++k) {
      TeacherTarget aim = chosen;
      aim.world_T_wrist =
          object.table_T_object * (nominal.equilibrium.world_T_object.inverse() * nominal.equilibrium.world_T_wrist);
      const TrialResult r = reach(aim);
      ++ex.tried;
      std::string side;
      const bool pass = r.success_lift && r.equilibrium.valid && equilibrium_sides_ok(hand, target.type, r.equilibrium, &side);
      const double m = pass ? object_motion_m(object, object.table_T_object, r.equilibrium.world_T_object) : motion;
      char line[160];
      if (pass)
        std::snprintf(line, sizeof line, ": re-aim %d: %s, the object moved %.1f mm (was %.1f mm)", k + 1,
                      m < motion ? "taken" : "not taken", 1e3 * m, 1e3 * motion);
      else
        std::snprintf(line, sizeof line, ": re-aim %d: not taken: %s", k + 1,
                      (r.success_lift ? "holds, but " + side : r.reason).c_str());
      say(name + line);
      if (!pass || !(m < motion)) break;
      chosen = aim;
      nominal = r;
      motion = m;
    }
  }

  // The example's grasp: the accepted reach's equilibrium, and that reach as the bundle's first.
  void take_equilibrium() {
    const EquilibriumState& eq = nominal.equilibrium;
    ex.world_T_object = eq.world_T_object;
    ex.world_T_wrist = eq.world_T_wrist;
    ex.object_T_wrist = eq.world_T_object.inverse() * eq.world_T_wrist;
    ex.configuration = eq.configuration;
    ex.motor = eq.motor;
    for (int l = 0; l < hand.num_links(); ++l)
      if (eq.contacts_per_link[static_cast<std::size_t>(l)] > 0)
        ex.contacts.emplace_back(hand.link(l).name, eq.contacts_per_link[static_cast<std::size_t>(l)]);
    ex.bundle.push_back(resample(nominal, options.waypoints));
  }

  // A reach to the chosen target from a perturbed start (direction, distance, turn), with a
  // perturbed duration and motor signal; six draws from rng in this order.
  formats::Grasp perturbed_reach() {
    const Eigen::Vector3d dir =
        perturb_direction(chosen.approach_direction.normalized(), deg(options.direction_noise_deg) * rng.uniform(), rng);
    const double distance = options.approach_distance * rng.uniform(0.6, 1.2);
    Eigen::Vector3d w = rng.normal_vector<3>();
    w = w.norm() > 1e-12 ? Eigen::Vector3d(w.normalized() * deg(options.rotation_noise_deg) * rng.uniform()) : Eigen::Vector3d::Zero();
    const double duration = options.approach_duration * rng.uniform(0.8, 1.25);
    const double close_start = rng.uniform(0.55, 0.8);
    const double sigma_end = rng.uniform(0.3, 0.6);
    formats::Grasp g;
    g.type = target.type;
    g.object = object.name;
    Pose start(chosen.world_T_wrist.position + distance * dir, chosen.world_T_wrist.rotation * quaternion_exp<double>(w));
    g.wrist_trajectory = {{0.0, start}, {duration, chosen.world_T_wrist}};
    g.motor = {{0.0, 0.0}, {close_start * duration, 0.0}, {duration, sigma_end}};
    return g;
  }

  // The bundle: perturbed reaches to the same target, kept when they hold at the example's
  // equilibrium.
  void grow_bundle() {
    for (int k = 0; k < options.max_tries && static_cast<int>(ex.bundle.size()) < options.trajectories; ++k) {
      const formats::Grasp g = perturbed_reach();
      const TrialResult r = run_trial(hand, object, g, options.trial);
      ++ex.tried;
      const bool keep = r.success_lift && equilibrium_matches(options, hand, ex, r.equilibrium) &&
                        equilibrium_sides_ok(hand, target.type, r.equilibrium, nullptr);
      if (keep) ex.bundle.push_back(resample(r, options.waypoints));
      say(name + ": reach " + std::to_string(k + 1) + " (" + std::to_string(ex.bundle.size()) + " kept): " +
          (keep ? "kept" : (r.success_lift ? "holds, but another equilibrium" : r.reason)));
    }
  }
};

}  // namespace

formats::DemoExample demonstrate_example(const hand::HandModel& hand, const objects::Object& object, const TeacherTarget& target,
                                const TeacherOptions& options, Rng& rng, const Progress& progress) {
  options.validate();
  Demonstration d(hand, object, target, options, rng, progress);
  if (!d.choose_variant()) return std::move(d.ex);
  d.re_aim();
  d.take_equilibrium();
  d.grow_bundle();
  return std::move(d.ex);
}

double object_motion_m(const objects::Object& object, const Pose& world_T_object_rest, const Pose& world_T_object) {
  double worst = 0.0;
  for (const Eigen::Vector3d& v : object.mesh.vertices)
    worst = std::max(worst, ((world_T_object * v) - (world_T_object_rest * v)).norm());
  return worst;
}

cloud::PointCloud training_cloud_view(const objects::Object& object, int k, int views, double voxel, Rng& rng) {
  if (views < 1 || k < 0 || k >= views) throw std::invalid_argument("training_cloud_view: need 0 <= k < views");
  cloud::CameraParams params;
  params.azimuth_deg = 30.0 + 360.0 * k / views;
  params.elevation_deg = 40.0;
  const cloud::CameraParams camera = objects::camera_looking_at(object, params);
  cloud::SensedCloud view = cloud::sense(objects::world_mesh(object), camera, rng);
  if (!(voxel > 0.0) || view.cloud.points.empty()) return view.cloud;
  cloud::PointCloud thin;
  thin.viewpoint = view.cloud.viewpoint;
  for (std::size_t i : cloud::voxel_query_points(view.cloud.points, voxel)) thin.points.push_back(view.cloud.points[i]);
  return thin;
}

formats::DemoSet demonstrate_all(const hand::HandModel& hand, const TeacherOptions& options, std::uint64_t seed, const Progress& progress) {
  options.validate();
  formats::DemoSet set;
  set.seed = seed;
  set.generator = "basin demonstrate --seed " + std::to_string(seed);
  set.hand = hand.name();
  for (int k = 0; k < hand.num_dofs(); ++k) set.joint_names.push_back(hand.dof_name(k));
  for (int l = 0; l < hand.num_links(); ++l) set.link_names.push_back(hand.link(l).name);
  std::map<std::string, objects::Object> objects_by_name;
  const std::vector<TeacherTarget> targets = teacher_targets();
  for (const TeacherTarget& t : targets)
    if (!objects_by_name.count(t.object)) objects_by_name.emplace(t.object, objects::make_object(t.object, options.catalogue));
  const Rng root(seed);
  set.examples.resize(targets.size());
  std::mutex progress_mutex;
  const Progress locked = [&](const std::string& line) {
    if (!progress) return;
    std::lock_guard<std::mutex> lock(progress_mutex);
    progress(line);
  };
  parallel_for(targets.size(), static_cast<std::size_t>(std::max(1, options.threads)), [&](std::size_t i) {
    Rng rng = root.split(i);
    set.examples[i] = demonstrate_example(hand, objects_by_name.at(targets[i].object), targets[i], options, rng, locked);
  });
  return set;
}

}  // namespace basin::sim
