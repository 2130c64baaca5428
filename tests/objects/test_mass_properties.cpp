// Oracles: closed-form mass properties of boxes, regular-polygon prisms and hollow
// cylinders; the parallel-axis theorem; rotation of the inertia tensor.
#include <gtest/gtest.h>

#include <cmath>

#include "basin/objects/mass_properties.hpp"
#include "basin/objects/mesh_builder.hpp"
#include "basin/objects/object.hpp"

namespace basin::objects {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Matrix3d box_inertia(double m, const Eigen::Vector3d& s) {
  return Eigen::Vector3d(m * (s.y() * s.y() + s.z() * s.z()) / 12, m * (s.x() * s.x() + s.z() * s.z()) / 12,
                         m * (s.x() * s.x() + s.y() * s.y()) / 12)
      .asDiagonal();
}

// A right prism on a regular N-gon of circumradius r (a vertex on +x), height h, about its
// centroid: polar area moment J = (N r⁴ / 12) sin(2π/N) (2 + cos(2π/N)), I_x = I_y = J/2.
Eigen::Matrix3d prism_inertia(double density, double r, double h, int n) {
  const double area = 0.5 * n * r * r * std::sin(2 * kPi / n);
  const double j = n * std::pow(r, 4) / 12.0 * std::sin(2 * kPi / n) * (2.0 + std::cos(2 * kPi / n));
  const double m = density * area * h;
  const double ixx = density * h * j / 2 + m * h * h / 12;
  return Eigen::Vector3d(ixx, ixx, density * h * j).asDiagonal();
}

TEST(MassProperties, BoxIsExact) {
  const Eigen::Vector3d s(0.3, 0.1, 0.2);
  const MassProperties p = solid_mass_properties(box_mesh(s, 0.03), 800.0);
  EXPECT_NEAR(p.volume, s.prod(), 1e-15);
  EXPECT_NEAR(p.mass, 800.0 * s.prod(), 1e-12);
  EXPECT_LT(p.centre_of_mass.norm(), 1e-14);
  EXPECT_LT((p.inertia - box_inertia(p.mass, s)).norm(), 1e-14);
}

TEST(MassProperties, MovedBoxRotatesInertiaAndMovesTheCentre) {
  const Eigen::Vector3d s(0.3, 0.1, 0.2);
  const Pose a_T_b(Eigen::Vector3d(0.5, -0.2, 1.0), Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())));
  const MassProperties p = solid_mass_properties(transformed(box_mesh(s), a_T_b), 800.0);
  const Eigen::Matrix3d rot = a_T_b.rotation.toRotationMatrix();
  EXPECT_LT((p.centre_of_mass - a_T_b.position).norm(), 1e-12);
  EXPECT_LT((p.inertia - rot * box_inertia(p.mass, s) * rot.transpose()).norm(), 1e-12);
}

TEST(MassProperties, SolidCylinderMatchesThePolygonPrismAndTheCircle) {
  const double r = 0.05, h = 0.12, rho = 1000.0;
  const int n = 48;
  const MassProperties p = solid_mass_properties(revolve({{0, 0}, {r, 0}, {r, h}, {0, h}}, n), rho);
  EXPECT_NEAR(p.mass, rho * 0.5 * n * r * r * std::sin(2 * kPi / n) * h, 1e-12);
  EXPECT_LT((p.centre_of_mass - Eigen::Vector3d(0, 0, h / 2)).norm(), 1e-14);
  EXPECT_LT((p.inertia - prism_inertia(rho, r, h, n)).norm(), 1e-12);
  // The round cylinder: I_zz = m r²/2, I_xx = m (3 r² + h²)/12, within the N-gon's error.
  const double m = rho * kPi * r * r * h;
  EXPECT_NEAR(p.inertia(2, 2) / (0.5 * m * r * r), 1.0, 0.01);
  EXPECT_NEAR(p.inertia(0, 0) / (m * (3 * r * r + h * h) / 12), 1.0, 0.01);
}

TEST(MassProperties, SumOfTwoHalvesIsTheWhole) {
  const Eigen::Vector3d half(0.1, 0.2, 0.3);
  MassProperties a = solid_mass_properties(transformed(box_mesh(half), Pose(Eigen::Vector3d(-0.05, 0, 0), Eigen::Quaterniond::Identity())), 500);
  const MassProperties b = solid_mass_properties(transformed(box_mesh(half), Pose(Eigen::Vector3d(0.05, 0, 0), Eigen::Quaterniond::Identity())), 500);
  a += b;
  const Eigen::Vector3d whole(0.2, 0.2, 0.3);
  EXPECT_NEAR(a.mass, 500 * whole.prod(), 1e-12);
  EXPECT_LT(a.centre_of_mass.norm(), 1e-14);
  EXPECT_LT((a.inertia - box_inertia(a.mass, whole)).norm(), 1e-13);
}

TEST(MassProperties, ThinSquarePlateShell) {
  // One square a × a in the z = 0 plane (open surface): a plate of thickness t.
  const double a = 0.2, t = 0.002, rho = 1000;
  cloud::TriangleMesh m;
  m.vertices = {{0, 0, 0}, {a, 0, 0}, {a, a, 0}, {0, a, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  const MassProperties p = shell_mass_properties(m, rho, t);
  const double mass = rho * a * a * t;
  EXPECT_NEAR(p.mass, mass, 1e-15);
  EXPECT_LT((p.centre_of_mass - Eigen::Vector3d(a / 2, a / 2, 0)).norm(), 1e-15);
  EXPECT_NEAR(p.inertia(0, 0), mass * a * a / 12, 1e-15);
  EXPECT_NEAR(p.inertia(1, 1), mass * a * a / 12, 1e-15);
  EXPECT_NEAR(p.inertia(2, 2), mass * a * a / 6, 1e-15);
  EXPECT_NEAR(p.inertia(0, 1), 0.0, 1e-15);
  EXPECT_THROW(shell_mass_properties(m, rho, 0.0), std::invalid_argument);
  EXPECT_THROW(solid_mass_properties(m, -1.0), std::invalid_argument);
}

// The catalogue's can: its mass is that of a hollow N-gon cylinder — outer prism minus
// inner prism, exactly — while its mesh (sealed) is the outer prism alone.
TEST(CatalogueMass, CanIsAHollowCylinder) {
  const Object can = make_object("can");
  const double r = 0.033, h = 0.122, t = 0.0015, rho = 7850.0 * 0.25 / 1.5;
  const int n = 48;
  const double k = 0.5 * n * std::sin(2 * kPi / n);
  const double ri = r - t, hi = h - 2 * t;
  EXPECT_NEAR(can.mass_kg, rho * k * (r * r * h - ri * ri * hi), 1e-12);
  EXPECT_LT((can.centre_of_mass - Eigen::Vector3d(0, 0, h / 2)).norm(), 1e-12);
  const Eigen::Matrix3d expected = prism_inertia(rho, r, h, n) - prism_inertia(rho, ri, hi, n);
  EXPECT_LT((can.inertia - expected).norm(), 1e-12 * expected.norm() + 1e-15);
  // The round hollow cylinder (continuum): a 48-gon has 0.29 % less area and 0.57 % less
  // polar moment than its circumscribed circle.
  const double mo = rho * kPi * r * r * h, mi = rho * kPi * ri * ri * hi;
  EXPECT_NEAR(can.mass_kg / (mo - mi), 1.0 - 0.0029, 0.0005);
  EXPECT_NEAR(can.inertia(2, 2) / (0.5 * (mo * r * r - mi * ri * ri)), 1.0 - 0.0057, 0.0005);
  EXPECT_NEAR(can.inertia(0, 0) / ((mo * (3 * r * r + h * h) - mi * (3 * ri * ri + hi * hi)) / 12), 1.0, 0.006);
  // The can is sealed: its mesh is the outer skin alone, the solid N-gon prism (not the
  // wall: that is what the mass model above describes).
  EXPECT_TRUE(can.sealed);
  EXPECT_NEAR(signed_volume(can.mesh), k * r * r * h, 1e-15);
  EXPECT_NEAR(can.material_volume_m3, k * (r * r * h - ri * ri * hi), 1e-15);
  const double side = n * 2.0 * r * std::sin(kPi / n) * h;
  EXPECT_NEAR(can.mesh.surface_area(), 2.0 * k * r * r + side, 1e-14);
}

TEST(CatalogueMass, BoxIsAHollowBox) {
  const Object box = make_object("box");
  const Eigen::Vector3d s(0.20, 0.08, 0.25), si = s - Eigen::Vector3d::Constant(0.004);
  const double rho = 700.0 * 0.5 / 2.0;
  EXPECT_NEAR(box.mass_kg, rho * (s.prod() - si.prod()), 1e-12);
  EXPECT_LT((box.centre_of_mass - Eigen::Vector3d(0, 0, 0.125)).norm(), 1e-12);
  const Eigen::Matrix3d expected = box_inertia(rho * s.prod(), s) - box_inertia(rho * si.prod(), si);
  EXPECT_LT((box.inertia - expected).norm(), 1e-12);
  // Sealed: the mesh is the outer box alone.
  EXPECT_TRUE(box.sealed);
  EXPECT_NEAR(signed_volume(box.mesh), s.prod(), 1e-15);
  EXPECT_NEAR(box.mesh.surface_area(), 2.0 * (s.x() * s.y() + s.y() * s.z() + s.x() * s.z()), 1e-14);
}

}  // namespace
}  // namespace basin::objects
