// basin/cloud/sensor.hpp — a virtual single-view depth camera.
//
// A pinhole camera looks at `target` from a point given by azimuth (about world +z, from
// +x), elevation (above the table plane z = 0) and distance. Each pixel's ray is cast
// against the mesh (closest hit); the hit's depth along the optical axis gets Gaussian
// noise N(0, noise²) from the caller's Rng. The cloud is in the world frame and records
// the camera position as its viewpoint.
//
// Coverage is the fraction of the mesh's surface area that the camera sees: area of the
// surface that is both inside the field of view and not occluded, over the total area.
//
// Camera model. position = target + distance·(cos e cos a, cos e sin a, sin e) for azimuth
// a and elevation e. The optical axis f = (target − position)/|·|; the image's right
// axis r = (−sin a, cos a, 0) (horizontal, so the image is never rolled); its up axis
// u = r × f. The focal length in pixels is (height/2)/tan(fov_y/2), square pixels, the
// principal point at the image centre. Pixel (column i, row j), row 0 at the top, casts
// the ray through its centre: d ∝ f + ((i + ½ − width/2)·r − (j + ½ − height/2)·u)/focal.
// Points come in row-major pixel order; pixels whose ray misses (or hits farther than
// max_range_m) give no point.
//
// Noise. A hit at range t along unit ray d has depth z = t (d·f); the returned point is
// position + d·(z + ε)/(d·f) with ε ~ N(0, noise_m²) drawn from the caller's Rng, one
// draw per returned point in pixel order. Same seed → same cloud, bit for bit.
//
// Ray casting: a bounding-volume hierarchy over the triangles (axis-aligned boxes, median
// split, built per call in O(T log T)) and Möller–Trumbore intersection in double
// precision; closest hit, back faces not culled (an open surface is seen from both sides).
// It holds no global state: sense() may run concurrently from several threads. (ODE's ray
// geoms were the first choice, but Debian's libode 0.16 keeps its trimesh collider cache
// in one process-wide global — `g_ccTrimeshCollidersCache`, TLS disabled — so concurrent
// ODE trimesh queries race, and a closest-hit ODE ray cost ~1.6 µs on 16 k triangles.)
//
// Coverage (definition and error). A surface point s is seen when it lies inside the
// view frustum (in front of the camera, within the image rectangle's angular extent,
// within max_range_m) and the segment from the camera to s meets the mesh no earlier than
// s (a tolerance of max(1 µm, 1e-6·range) absorbs round-off). Coverage is
// the seen area over the total area, estimated by stratified sampling: triangle t of area
// A_t (total A) gets n_t = max(1, round(M·A_t/A)) points of a fixed low-discrepancy
// sequence (R2, folded into the triangle) and contributes A_t·(seen_t/n_t). The estimate
// is deterministic (no Rng involved) and exact for triangles entirely seen or unseen
// (every face of a convex polyhedron); only partly seen triangles carry error, at most
// their area in total and typically a few 1/n_t of it — a standard error below 1/(2√M)
// in the worst case. Coverage is geometric visibility from the optical centre: it does
// not depend on pixel resolution or on depth noise.
#pragma once

#include <Eigen/Core>

#include "basin/cloud/mesh.hpp"
#include "basin/core/rng.hpp"

namespace basin::cloud {

struct CameraParams {
  int width = 320;                 ///< pixels
  int height = 240;                ///< pixels
  double fov_y_deg = 45.0;         ///< vertical field of view, degrees
  double azimuth_deg = 30.0;       ///< camera azimuth about world +z, degrees from +x
  double elevation_deg = 40.0;     ///< camera elevation above the horizontal, degrees
  double distance_m = 0.65;        ///< camera to target, metres
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  ///< point looked at (world frame)
  double noise_m = 0.0005;         ///< standard deviation of depth noise, metres
  double max_range_m = 3.0;        ///< rays beyond this see nothing

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
  /// Camera position in the world frame.
  Eigen::Vector3d position() const;
};

struct SensedCloud {
  PointCloud cloud;       ///< points (world frame), viewpoint = camera position
  double coverage = 0.0;  ///< fraction of the mesh surface area seen, in [0, 1]
};

/// Default number of coverage sample points M (see the header comment).
inline constexpr int kCoverageSamples = 20000;

/// Renders one view of `world_mesh` (already placed in the world). Deterministic given rng.
/// Throws std::invalid_argument for bad camera parameters or a mesh without triangles or
/// with an index out of range.
SensedCloud sense(const TriangleMesh& world_mesh, const CameraParams& camera, Rng& rng);

/// The coverage of `world_mesh` from `camera` with M = `samples` sample points (≥ 1).
double visible_area_fraction(const TriangleMesh& world_mesh, const CameraParams& camera,
                             int samples = kCoverageSamples);

/// One ray against a mesh: the range t ∈ [0, max_range] of the closest hit from `origin`
/// along unit `direction`, or a negative value when the ray misses. This builds the
/// hierarchy on each call (tests and one-off queries); sense() builds it once per view.
double cast_ray(const TriangleMesh& world_mesh, const Eigen::Vector3d& origin,
                const Eigen::Vector3d& direction, double max_range);

}  // namespace basin::cloud
