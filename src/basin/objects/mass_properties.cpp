#include "basin/objects/mass_properties.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace basin::objects {
namespace {

Eigen::Vector3d bbox_centre(const cloud::TriangleMesh& mesh) {
  if (mesh.vertices.empty()) return Eigen::Vector3d::Zero();
  Eigen::Vector3d lo = mesh.vertices[0], hi = mesh.vertices[0];
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return 0.5 * (lo + hi);
}

// Inertia tensor about the centre of mass from the second moments S = ∫ρ x xᵀ about a
// reference point and the centre of mass c relative to that point.
Eigen::Matrix3d inertia_about_com(const Eigen::Matrix3d& second_moment, double mass, const Eigen::Vector3d& c) {
  const Eigen::Matrix3d about_ref = second_moment.trace() * Eigen::Matrix3d::Identity() - second_moment;
  return about_ref - mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
}

// Inertia about a point displaced by -d from the centre of mass (parallel-axis theorem).
Eigen::Matrix3d parallel_axis(const Eigen::Matrix3d& inertia_com, double mass, const Eigen::Vector3d& d) {
  Eigen::Matrix3d shift;
  const double d2 = d.dot(d);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) shift(i, j) = (i == j ? d2 : 0.0) - d[i] * d[j];
  return inertia_com + mass * shift;
}

void subexpressions(double w0, double w1, double w2, double& f1, double& f2, double& f3, double& g0, double& g1,
                    double& g2) {
  const double temp0 = w0 + w1;
  f1 = temp0 + w2;
  const double temp1 = w0 * w0;
  const double temp2 = temp1 + w1 * temp0;
  f2 = temp2 + w2 * f1;
  f3 = w0 * temp1 + w1 * temp2 + w2 * f2;
  g0 = f2 + w0 * (f1 + w0);
  g1 = f2 + w1 * (f1 + w1);
  g2 = f2 + w2 * (f1 + w2);
}

}  // namespace

MassProperties& MassProperties::operator+=(const MassProperties& other) {
  const double m = mass + other.mass;
  if (m <= 0.0) {
    volume += other.volume;
    return *this;
  }
  const Eigen::Vector3d c = (mass * centre_of_mass + other.mass * other.centre_of_mass) / m;
  inertia = parallel_axis(inertia, mass, centre_of_mass - c) + parallel_axis(other.inertia, other.mass, other.centre_of_mass - c);
  centre_of_mass = c;
  mass = m;
  volume += other.volume;
  return *this;
}

MassProperties solid_mass_properties(const cloud::TriangleMesh& mesh, double density) {
  if (!(density > 0.0) || !std::isfinite(density))
    throw std::invalid_argument("solid_mass_properties: density must be positive, got " + std::to_string(density));
  const Eigen::Vector3d ref = bbox_centre(mesh);
  // intg: 1, x, y, z, x², y², z², xy, yz, zx (Eberly's order).
  double intg[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d p0 = mesh.vertices[t[0]] - ref, p1 = mesh.vertices[t[1]] - ref, p2 = mesh.vertices[t[2]] - ref;
    const Eigen::Vector3d d = (p1 - p0).cross(p2 - p0);
    double f1x, f2x, f3x, g0x, g1x, g2x, f1y, f2y, f3y, g0y, g1y, g2y, f1z, f2z, f3z, g0z, g1z, g2z;
    subexpressions(p0.x(), p1.x(), p2.x(), f1x, f2x, f3x, g0x, g1x, g2x);
    subexpressions(p0.y(), p1.y(), p2.y(), f1y, f2y, f3y, g0y, g1y, g2y);
    subexpressions(p0.z(), p1.z(), p2.z(), f1z, f2z, f3z, g0z, g1z, g2z);
    intg[0] += d.x() * f1x;
    intg[1] += d.x() * f2x;
    intg[2] += d.y() * f2y;
    intg[3] += d.z() * f2z;
    intg[4] += d.x() * f3x;
    intg[5] += d.y() * f3y;
    intg[6] += d.z() * f3z;
    intg[7] += d.x() * (p0.y() * g0x + p1.y() * g1x + p2.y() * g2x);
    intg[8] += d.y() * (p0.z() * g0y + p1.z() * g1y + p2.z() * g2y);
    intg[9] += d.z() * (p0.x() * g0z + p1.x() * g1z + p2.x() * g2z);
  }
  const double mult[10] = {1.0 / 6, 1.0 / 24, 1.0 / 24, 1.0 / 24, 1.0 / 60, 1.0 / 60, 1.0 / 60, 1.0 / 120, 1.0 / 120, 1.0 / 120};
  for (int i = 0; i < 10; ++i) intg[i] *= mult[i];

  MassProperties out;
  out.volume = intg[0];
  out.mass = density * intg[0];
  if (intg[0] == 0.0) return out;
  const Eigen::Vector3d c(intg[1] / intg[0], intg[2] / intg[0], intg[3] / intg[0]);
  Eigen::Matrix3d s;
  s << intg[4], intg[7], intg[9],  //
      intg[7], intg[5], intg[8],   //
      intg[9], intg[8], intg[6];
  out.centre_of_mass = ref + c;
  out.inertia = inertia_about_com(density * s, out.mass, c);
  return out;
}

MassProperties shell_mass_properties(const cloud::TriangleMesh& mesh, double density, double thickness) {
  if (!(density > 0.0) || !std::isfinite(density))
    throw std::invalid_argument("shell_mass_properties: density must be positive, got " + std::to_string(density));
  if (!(thickness > 0.0) || !std::isfinite(thickness))
    throw std::invalid_argument("shell_mass_properties: thickness must be positive, got " + std::to_string(thickness));
  const Eigen::Vector3d ref = bbox_centre(mesh);
  double area = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d p0 = mesh.vertices[t[0]] - ref, p1 = mesh.vertices[t[1]] - ref, p2 = mesh.vertices[t[2]] - ref;
    const double a = 0.5 * (p1 - p0).cross(p2 - p0).norm();
    const Eigen::Vector3d s = p0 + p1 + p2;
    area += a;
    first += a * s / 3.0;
    // ∫ x xᵀ dA over a triangle = A/12 (Σ v vᵀ + s sᵀ).
    second += (a / 12.0) * (p0 * p0.transpose() + p1 * p1.transpose() + p2 * p2.transpose() + s * s.transpose());
  }
  MassProperties out;
  out.volume = area * thickness;
  out.mass = density * out.volume;
  if (area == 0.0) return out;
  const Eigen::Vector3d c = first / area;
  out.centre_of_mass = ref + c;
  out.inertia = inertia_about_com(density * thickness * second, out.mass, c);
  return out;
}

double signed_volume(const cloud::TriangleMesh& mesh) {
  const Eigen::Vector3d ref = bbox_centre(mesh);
  double v = 0.0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d p0 = mesh.vertices[t[0]] - ref, p1 = mesh.vertices[t[1]] - ref, p2 = mesh.vertices[t[2]] - ref;
    v += p0.dot(p1.cross(p2));
  }
  return v / 6.0;
}

void apply_mass_and_bounds(Object& object, const MassProperties& mass) {
  object.mass_kg = mass.mass;
  object.material_volume_m3 = mass.volume;
  object.centre_of_mass = mass.centre_of_mass;
  object.inertia = mass.inertia;
  object.bounds_min = object.mesh.min_corner();
  object.bounds_max = object.mesh.max_corner();
}

}  // namespace basin::objects
