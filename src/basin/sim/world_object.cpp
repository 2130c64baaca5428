// The object of a Simulation: its dynamic body and its geoms, the catalogue's primitive shapes
// or else its triangle mesh (world.hpp, "The world"). See world_impl.h.
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <ode/ode.h>

#include "basin/sim/world_impl.h"

namespace basin::sim {

using detail::set_body_pose;
using detail::set_geom_offset;
using detail::trimesh_lock;

void Simulation::Impl::build_object(const Pose& world_T_object) {
  const Eigen::Matrix3d inertia = checked_object_inertia();
  create_object_body(world_T_object, inertia);
  const objects::Object& o = *object;
  const Pose com_T_object(-object_com, Eigen::Quaterniond::Identity());
  if (!o.shapes.empty()) {
    for (const objects::Shape& s : o.shapes) {
      dGeomID g = create_object_shape(s);
      dGeomSetBody(g, object_body);
      set_geom_offset(g, com_T_object * s.object_T_shape);
      dGeomSetData(g, tag(GeomKind::kObject, -1));
    }
  } else {
    add_object_trimesh();
  }
}

Eigen::Matrix3d Simulation::Impl::checked_object_inertia() const {
  const objects::Object& o = *object;
  if (!std::isfinite(o.mass_kg) || o.mass_kg <= 0.0)
    throw std::invalid_argument("Simulation: object '" + o.name + "' has no positive mass");
  const Eigen::Matrix3d inertia = 0.5 * (o.inertia + o.inertia.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
  if (!inertia.allFinite() || eig.eigenvalues().minCoeff() <= 0.0)
    throw std::invalid_argument("Simulation: object '" + o.name + "' has an inertia tensor that is not positive definite");
  return inertia;
}

void Simulation::Impl::create_object_body(const Pose& world_T_object, const Eigen::Matrix3d& inertia) {
  const objects::Object& o = *object;
  object_com = o.centre_of_mass;
  object_body = dBodyCreate(world);
  dMass m;
  dMassSetParameters(&m, o.mass_kg, 0, 0, 0, inertia(0, 0), inertia(1, 1), inertia(2, 2), inertia(0, 1), inertia(0, 2),
                     inertia(1, 2));
  dBodySetMass(object_body, &m);
  const Pose world_T_com = world_T_object * Pose(object_com, Eigen::Quaterniond::Identity());
  set_body_pose(object_body, world_T_com.position, world_T_com.rotation);
  dBodySetAutoDisableFlag(object_body, 0);
  dBodySetGyroscopicMode(object_body, 1);
}

dGeomID Simulation::Impl::create_object_shape(const objects::Shape& s) {
  dGeomID g = nullptr;
  switch (s.kind) {
    case objects::Shape::Kind::Box: g = dCreateBox(object_space, s.size.x(), s.size.y(), s.size.z()); break;
    case objects::Shape::Kind::Capsule: g = dCreateCapsule(object_space, s.size.x(), s.size.y()); break;
    case objects::Shape::Kind::Cylinder: g = dCreateCylinder(object_space, s.size.x(), s.size.y()); break;
    case objects::Shape::Kind::Sphere: g = dCreateSphere(object_space, s.size.x()); break;
    case objects::Shape::Kind::Convex: g = create_convex(s); break;
  }
  return g;
}

// A convex piece: its points, one plane and one triangle per face of non-zero area; the
// arrays stay in the deques, which ODE reads in place.
dGeomID Simulation::Impl::create_convex(const objects::Shape& s) {
  std::vector<double> planes, points;
  std::vector<unsigned int> polys;
  for (const Eigen::Vector3d& p : s.convex_points) points.insert(points.end(), {p.x(), p.y(), p.z()});
  for (const Eigen::Vector3i& f : s.convex_faces) {
    const Eigen::Vector3d a = s.convex_points[static_cast<std::size_t>(f[0])];
    const Eigen::Vector3d b = s.convex_points[static_cast<std::size_t>(f[1])];
    const Eigen::Vector3d c = s.convex_points[static_cast<std::size_t>(f[2])];
    Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.norm() <= 0.0) continue;
    n.normalize();
    planes.insert(planes.end(), {n.x(), n.y(), n.z(), n.dot(a)});
    polys.insert(polys.end(), {3u, static_cast<unsigned>(f[0]), static_cast<unsigned>(f[1]), static_cast<unsigned>(f[2])});
  }
  convex_planes.push_back(std::move(planes));
  convex_points.push_back(std::move(points));
  convex_polygons.push_back(std::move(polys));
  return dCreateConvex(object_space, convex_planes.back().data(), static_cast<unsigned>(convex_planes.back().size() / 4),
                       convex_points.back().data(), static_cast<unsigned>(convex_points.back().size() / 3),
                       convex_polygons.back().data());
}

// The mesh's vertices relative to the centre of mass; the arrays stay in the deques, which
// ODE reads in place.
void Simulation::Impl::add_object_trimesh() {
  const objects::Object& o = *object;
  if (o.mesh.triangles.empty()) throw std::invalid_argument("Simulation: object '" + o.name + "' has neither shapes nor a mesh");
  std::vector<double> v;
  v.reserve(3 * o.mesh.vertices.size());
  for (const Eigen::Vector3d& p : o.mesh.vertices) {
    const Eigen::Vector3d c = p - object_com;
    v.insert(v.end(), {c.x(), c.y(), c.z()});
  }
  std::vector<int> idx;
  idx.reserve(3 * o.mesh.triangles.size());
  const int nv = static_cast<int>(o.mesh.vertices.size());
  for (const Eigen::Vector3i& t : o.mesh.triangles) {
    if (t.minCoeff() < 0 || t.maxCoeff() >= nv) throw std::invalid_argument("Simulation: object '" + o.name + "' mesh index out of range");
    idx.insert(idx.end(), {t[0], t[1], t[2]});
  }
  trimesh_vertices.push_back(std::move(v));
  trimesh_indices.push_back(std::move(idx));
  const std::unique_lock<std::mutex> lock = trimesh_lock(true);
  dTriMeshDataID data = dGeomTriMeshDataCreate();
  trimesh_data.push_back(data);
  dGeomTriMeshDataBuildDouble(data, trimesh_vertices.back().data(), 3 * static_cast<int>(sizeof(double)), nv,
                              trimesh_indices.back().data(), static_cast<int>(trimesh_indices.back().size()),
                              3 * static_cast<int>(sizeof(int)));
  dGeomID g = dCreateTriMesh(object_space, data, nullptr, nullptr, nullptr);
  dGeomSetBody(g, object_body);
  dGeomSetData(g, tag(GeomKind::kObject, -1));
}

}  // namespace basin::sim
