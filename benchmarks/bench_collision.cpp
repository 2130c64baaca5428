// bench_collision — the collision expert's query, basin's PointGrid against FCL, in one run.
//
// The query: the deepest penetration of the seen cloud into the posed hand,
//   max over points p and shapes S of depth_S(p),  depth_S(p) = distance from p to S's
//   surface when p is inside S (0 when no point is inside any shape),
// i.e. hand::max_penetration, which GraspLikelihood::collision calls at every waypoint.
//
// Data: the SoftHand (23 shapes: 22 boxes, 1 cylinder), the catalogue's mug_round seen from
// the default single view (cloud::sense, seed 1), and a fixed set of hand poses: the final
// poses (world_T_wrist, h_c) of inference seeds, 200 per grasp type (infer::make_seeds over
// query densities at K_Q = 2 000, seeds Rng(2).split(type)). The models are, in this order
// of preference, the models.json named by BASIN_INFER_MODELS, learned from the shipped
// demonstrations (data/demos), or synthetic (tests/infer/synthetic_models.hpp); the label
// says which. Each iteration poses the hand at the next pose (cycling) and answers the query.
//
//   BM_PoseOnly               forward_kinematics + update_geometry alone (in every row below)
//   BM_PenetrationPointGrid   hand::max_penetration over a PointGrid (cell 0.01 m, as infer)
//   BM_PenetrationFcl         FCL 0.7: the cloud as a broadphase manager of
//                             zero-radius fcl::Sphere objects, built once; the hand's shapes
//                             as fcl::Box / fcl::Cylinder objects, re-posed per pose; every
//                             overlapping pair through fcl::collide with contacts, the deepest
//                             contact kept. Arg 0: the manager, 0 DynamicAABBTree, 1 its
//                             _Array variant; arg 1: 0 one cloud query per hand shape, 1 the
//                             hand's shapes in a second manager of the same kind, manager
//                             against manager
//   BM_FclBroadphaseOnly      manager against manager, the broadphase alone (pairs counted, no
//                             narrow phase; arg: the manager): a lower bound on any answer
//                             through FCL's broadphase, not the query
//   BM_PenetrationLinearScan  hand::max_penetration over the plain point vector (brute force)
//
// Agreement: at setup every pose is answered by every path; the counters give the fraction
// of poses on which all four FCL variants' depth equals the PointGrid's within 1e-9 m
// (fcl_agree; linear_agree for the linear scan), the largest difference
// (fcl_max_abs_diff_m), the fraction on which FCL's deepest point is the same point
// (fcl_same_point; none = none), the fraction with some penetration, and the mean number of
// overlapping pairs FCL's broadphase hands its narrow phase per pose.
// A zero-radius sphere makes FCL's sphere–box and sphere–cylinder contact depth exactly
// the point's distance to the surface (fcl/narrowphase/detail/primitive_shape_algorithm).
//
// Run: build-dir/bin/bench_collision --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/broadphase/broadphase_dynamic_AABB_tree_array.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bench_models.hpp"
#include "basin/cloud/sensor.hpp"
#include "basin/core/io.hpp"
#include "basin/hand/geometry.hpp"
#include "basin/hand/kinematics.hpp"
#include "basin/infer/pipeline.hpp"
#include "basin/infer/query_density.hpp"
#include "basin/learn/learner.hpp"
#include "basin/objects/object.hpp"

namespace {

using namespace basin;

constexpr double kTolerance = 1e-9;  // m, FCL against basin
constexpr int kSeedsPerType = 200;
constexpr int kQueryKernels = 2000;

/// What an FCL object stands for (its user data).
struct Tag {
  bool hand = false;
  int index = -1;  ///< point index, or shape index into HandData::shapes
};

/// Deepest contact over the pairs the broadphase reports.
struct FclQuery {
  fcl::CollisionRequestd request{1, true};  // one contact per pair, with depth
  fcl::CollisionResultd result;
  double depth = 0.0;
  int point = -1;
  long pairs = 0;     ///< pairs whose bounding boxes overlap (the narrow phase's calls)
  long contacts = 0;  ///< pairs in contact
};

bool deepest_contact(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
  FclQuery& q = *static_cast<FclQuery*>(data);
  ++q.pairs;
  q.result.clear();
  if (fcl::collide(a, b, q.request, q.result) == 0) return false;
  ++q.contacts;
  const double d = q.result.getContact(0).penetration_depth;
  if (d > q.depth) {
    q.depth = d;
    const Tag* ta = static_cast<const Tag*>(a->getUserData());
    const Tag* tb = static_cast<const Tag*>(b->getUserData());
    q.point = ta->hand ? tb->index : ta->index;
  }
  return false;  // keep going: every pair
}

/// The broadphase alone: counts the overlapping pairs, answers nothing (a lower bound on
/// any query through FCL's broadphase).
bool count_pair(fcl::CollisionObjectd*, fcl::CollisionObjectd*, void* data) {
  ++static_cast<FclQuery*>(data)->pairs;
  return false;
}

struct Data {
  hand::HandModel hand = hand::HandModel::softhand();
  std::string source;
  cloud::PointCloud cloud;
  std::unique_ptr<hand::PointGrid> grid;
  std::vector<Pose> world_T_wrist;
  std::vector<Eigen::VectorXd> configuration;

  // FCL: the cloud, built once; the hand's shapes, re-posed per pose.
  std::vector<Tag> point_tags, shape_tags;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> point_objects, shape_objects;
  /// managers[k]: the cloud's and the hand's, k = 0 DynamicAABBTreeCollisionManager,
  /// k = 1 DynamicAABBTreeCollisionManager_Array (the same tree, nodes in one array).
  struct Managers {
    std::unique_ptr<fcl::BroadPhaseCollisionManagerd> cloud, hand;
  };
  Managers managers[2];

  // Agreement over every pose (filled once).
  int penetrating = 0;
  int agree_fcl = 0, agree_linear = 0, same_point = 0;
  double max_diff = 0.0, max_depth = 0.0;
  long fcl_pairs = 0, fcl_contacts = 0;

  Data() {
    const learn::GraspModels models = bench::benchmark_models(hand, source);
    const objects::Object mug = objects::make_object("mug_round");
    Rng rng(1);
    cloud = cloud::sense(objects::world_mesh(mug), objects::camera_looking_at(mug), rng).cloud;
    cloud::ObjectModelOptions oo;
    oo.features.radius = models.options.feature_radius;
    const cloud::ObjectModel object = cloud::make_object_model(cloud, oo);
    grid = std::make_unique<hand::PointGrid>(cloud.points, 0.01);

    infer::QueryOptions qo;
    qo.kernels = kQueryKernels;
    const infer::QueryDensitySet queries = infer::make_query_densities(models, object, qo, 1);
    for (std::size_t t = 0; t < models.types.size(); ++t) {
      const density::VectorDensity configuration_model = models.types[t].configuration_model();
      const std::vector<infer::Seed> seeds =
          infer::make_seeds(hand, models.types[t], queries[t], configuration_model, kSeedsPerType,
                            0.0, Rng(2).split(t));
      for (const infer::Seed& s : seeds) {
        world_T_wrist.push_back(s.world_T_wrist);
        configuration.push_back(s.configuration);
      }
    }

    build_fcl();
    check_agreement();
  }

  void build_fcl() {
    const auto point_geometry = std::make_shared<fcl::Sphered>(0.0);
    point_tags.resize(cloud.points.size());
    std::vector<fcl::CollisionObjectd*> raw;
    for (std::size_t i = 0; i < cloud.points.size(); ++i) {
      point_tags[i] = {false, static_cast<int>(i)};
      auto o = std::make_unique<fcl::CollisionObjectd>(point_geometry);
      o->setTranslation(cloud.points[i]);
      o->computeAABB();
      o->setUserData(&point_tags[i]);
      raw.push_back(o.get());
      point_objects.push_back(std::move(o));
    }
    managers[0].cloud = std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>();
    managers[1].cloud = std::make_unique<fcl::DynamicAABBTreeCollisionManager_Arrayd>();
    managers[0].hand = std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>();
    managers[1].hand = std::make_unique<fcl::DynamicAABBTreeCollisionManager_Arrayd>();
    for (Managers& m : managers) {
      m.cloud->registerObjects(raw);
      m.cloud->setup();
    }

    hand::HandData hd(hand);
    hand::forward_kinematics(hand, hd, world_T_wrist.front(), configuration.front());
    hand::update_geometry(hand, hd);
    shape_tags.resize(hd.shapes.size());
    raw.clear();
    for (std::size_t s = 0; s < hd.shapes.size(); ++s) {
      const hand::PosedShape& posed = hd.shapes[s];
      const hand::Shape& shape =
          hand.link(posed.link).shapes[static_cast<std::size_t>(posed.shape)];
      std::shared_ptr<fcl::CollisionGeometryd> geometry;
      switch (shape.type) {
        case hand::ShapeType::kBox:
          geometry = std::make_shared<fcl::Boxd>(2.0 * shape.half_extents);
          break;
        case hand::ShapeType::kCylinder:
          geometry = std::make_shared<fcl::Cylinderd>(shape.radius, 2.0 * shape.half_length);
          break;
        case hand::ShapeType::kSphere:
          geometry = std::make_shared<fcl::Sphered>(shape.radius);
          break;
      }
      shape_tags[s] = {true, static_cast<int>(s)};
      auto o = std::make_unique<fcl::CollisionObjectd>(geometry);
      o->setUserData(&shape_tags[s]);
      raw.push_back(o.get());
      shape_objects.push_back(std::move(o));
    }
    pose_fcl(hd);
    for (Managers& m : managers) {
      m.hand->registerObjects(raw);
      m.hand->setup();
    }
  }

  /// The hand's FCL objects at data's posed shapes (update_geometry has run).
  void pose_fcl(const hand::HandData& hd) {
    for (std::size_t s = 0; s < hd.shapes.size(); ++s) {
      shape_objects[s]->setTransform(hd.shapes[s].world_R_shape, hd.shapes[s].world_p_shape);
      shape_objects[s]->computeAABB();
    }
  }

  /// FCL's deepest penetration at data's pose, with managers[kind]; against_manager: the
  /// hand's manager against the cloud's (else one cloud query per hand shape).
  double fcl_depth(const hand::HandData& hd, int kind, bool against_manager, FclQuery& q) {
    pose_fcl(hd);
    q.depth = 0.0;
    q.point = -1;
    const Managers& m = managers[kind];
    if (against_manager) {
      m.hand->update();
      m.cloud->collide(m.hand.get(), &q, deepest_contact);
    } else {
      for (const auto& o : shape_objects) m.cloud->collide(o.get(), &q, deepest_contact);
    }
    return q.depth;
  }

  void check_agreement() {
    hand::HandData hd(hand);
    FclQuery q;
    for (std::size_t i = 0; i < world_T_wrist.size(); ++i) {
      hand::forward_kinematics(hand, hd, world_T_wrist[i], configuration[i]);
      hand::update_geometry(hand, hd);
      const hand::Penetration basin = hand::max_penetration(hand, hd, *grid);
      const double basin_depth = basin.depth;
      const double linear = hand::max_penetration(hand, hd, cloud.points).depth;
      penetrating += basin_depth > 0.0;
      agree_linear += std::abs(linear - basin_depth) <= kTolerance;
      max_depth = std::max(max_depth, basin_depth);
      bool all = true;
      for (int kind = 0; kind < 2; ++kind) {
        for (bool against_manager : {false, true}) {
          q.pairs = q.contacts = 0;
          const double diff = std::abs(fcl_depth(hd, kind, against_manager, q) - basin_depth);
          all = all && diff <= kTolerance;
          max_diff = std::max(max_diff, diff);
        }
      }
      agree_fcl += all;
      same_point += q.point == basin.point;  // the last variant's
      fcl_pairs += q.pairs;  // the last variant's (every variant hands over the same pairs)
      fcl_contacts += q.contacts;
    }
  }

  void label(benchmark::State& state) const {
    const double n = static_cast<double>(world_T_wrist.size());
    state.counters["poses"] = n;
    state.counters["points"] = static_cast<double>(cloud.points.size());
    state.counters["hand_shapes"] = static_cast<double>(shape_objects.size());
    state.counters["penetrating_fraction"] = penetrating / n;
    state.counters["max_depth_m"] = max_depth;
    state.counters["fcl_agree"] = agree_fcl / n;
    state.counters["fcl_same_point"] = same_point / n;
    state.counters["linear_agree"] = agree_linear / n;
    state.counters["fcl_max_abs_diff_m"] = max_diff;
    state.counters["fcl_pairs_per_pose"] = static_cast<double>(fcl_pairs) / n;
    state.counters["fcl_contacts_per_pose"] = static_cast<double>(fcl_contacts) / n;
    state.SetLabel(source + ", mug_round, seeds' final poses");
  }
};

Data& data() {
  static Data d;
  return d;
}

/// Every pose in turn: forward kinematics, update_geometry, then `query(hand data)`.
template <typename Query>
void per_pose(benchmark::State& state, Query&& query) {
  Data& d = data();
  hand::HandData hd(d.hand);
  std::size_t i = 0;
  for (auto _ : state) {
    hand::forward_kinematics(d.hand, hd, d.world_T_wrist[i], d.configuration[i]);
    hand::update_geometry(d.hand, hd);
    benchmark::DoNotOptimize(query(hd));
    i = (i + 1) % d.world_T_wrist.size();
  }
  state.SetItemsProcessed(state.iterations());
  d.label(state);
}

void BM_PoseOnly(benchmark::State& state) {
  per_pose(state, [](const hand::HandData& hd) { return hd.aabb_min.x(); });
}
BENCHMARK(BM_PoseOnly)->Unit(benchmark::kMicrosecond);

void BM_PenetrationPointGrid(benchmark::State& state) {
  Data& d = data();
  per_pose(state, [&](hand::HandData& hd) { return hand::max_penetration(d.hand, hd, *d.grid).depth; });
}
BENCHMARK(BM_PenetrationPointGrid)->Unit(benchmark::kMicrosecond);

void BM_PenetrationFcl(benchmark::State& state) {
  Data& d = data();
  FclQuery q;
  const int kind = static_cast<int>(state.range(0));
  const bool against_manager = state.range(1) == 1;
  per_pose(state, [&](hand::HandData& hd) { return d.fcl_depth(hd, kind, against_manager, q); });
}
BENCHMARK(BM_PenetrationFcl)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMicrosecond);

void BM_FclBroadphaseOnly(benchmark::State& state) {
  Data& d = data();
  hand::HandData hd(d.hand);
  FclQuery q;
  const Data::Managers& m = d.managers[state.range(0)];
  std::size_t i = 0;
  for (auto _ : state) {
    hand::forward_kinematics(d.hand, hd, d.world_T_wrist[i], d.configuration[i]);
    hand::update_geometry(d.hand, hd);
    d.pose_fcl(hd);
    m.hand->update();
    m.cloud->collide(m.hand.get(), &q, count_pair);
    benchmark::DoNotOptimize(q.pairs);
    i = (i + 1) % d.world_T_wrist.size();
  }
  state.SetItemsProcessed(state.iterations());
  d.label(state);
}
BENCHMARK(BM_FclBroadphaseOnly)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_PenetrationLinearScan(benchmark::State& state) {
  Data& d = data();
  per_pose(state, [&](hand::HandData& hd) { return hand::max_penetration(d.hand, hd, d.cloud.points).depth; });
}
BENCHMARK(BM_PenetrationLinearScan)->Unit(benchmark::kMicrosecond);

}  // namespace
