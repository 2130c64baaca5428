// `basin sense` — one partial depth view of an object at rest on the table, as a cloud.
//
//   basin sense --object NAME | --mesh FILE [--scale S]
//               [--azimuth DEG --elevation DEG --distance M] [--width PX --height PX --fov DEG]
//               [--noise M] [--seed S] --out FILE.pcd|.ply
//
// The object is placed at its rest pose (objects::Object::table_T_object), the camera
// looks at the centre of its bounding box, and the cloud is written with the camera
// position as its viewpoint. The last line printed is "coverage: 0.183", the fraction of
// the mesh's surface area the view sees (cloud/sensor.hpp). A catalogue object's mesh is
// its real surface (objects/object.hpp): an open vessel's inside counts, a sealed body has
// its outer skin only.
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "basin/cloud/mesh.hpp"
#include "basin/cloud/sensor.hpp"
#include "basin/core/io.hpp"
#include "basin/core/rng.hpp"
#include "basin/objects/object.hpp"
#include "command.hpp"
#include "commands.hpp"

namespace basin::cli {
namespace {

struct SenseOptions {
  std::string object;
  std::string mesh;
  objects::MeshImport import;
  cloud::CameraParams camera;
  std::uint64_t seed = 1;
  std::string out;
};

void run_sense(const SenseOptions& o) {
  if (o.object.empty() == o.mesh.empty()) throw UsageError("sense: give exactly one of --object NAME or --mesh FILE");
  check_mesh_import_options(o.import, !o.mesh.empty(), "sense", "--mesh");
  const std::string ext = file_extension(o.out);
  if (ext != ".pcd" && ext != ".ply") throw UsageError("--out must end in .pcd or .ply, got '" + o.out + "'");
  o.camera.validate();  // std::invalid_argument naming the field: exit 2

  const objects::Object object =
      o.object.empty() ? load_user_mesh(o.mesh, o.import, "sense") : named_object(o.object, PadFriction{}, "sense");
  const cloud::CameraParams camera = objects::camera_looking_at(object, o.camera);
  Rng rng(o.seed);
  const cloud::SensedCloud sensed = cloud::sense(objects::world_mesh(object), camera, rng);
  if (sensed.cloud.points.empty())
    throw std::runtime_error("sense: the camera sees no point of '" + object.name +
                             "' (check --azimuth, --elevation, --distance, --fov)");
  cloud::save_cloud(o.out, sensed.cloud);
  const Eigen::Vector3d& v = sensed.cloud.viewpoint;
  std::printf("wrote %s: %zu points of %s, camera at (%.4f, %.4f, %.4f) m looking at (%.4f, %.4f, %.4f) m\n",
              o.out.c_str(), sensed.cloud.points.size(), object.name.c_str(), v.x(), v.y(), v.z(), camera.target.x(),
              camera.target.y(), camera.target.z());
  std::printf("coverage: %.3f\n", sensed.coverage);
  std::fflush(stdout);
}

}  // namespace

void add_sense_command(CLI::App& app) {
  auto opts = std::make_shared<SenseOptions>();
  CLI::App* sub = app.add_subcommand("sense", "render one partial depth view of an object into a cloud");
  sub->footer(
      "The object rests on the table (z = 0); the camera looks at the centre of its bounding box from\n"
      "azimuth (about +z, from +x), elevation (above the table) and distance. The last line printed is\n"
      "'coverage: F', the fraction of the mesh's surface area the view sees (a catalogue object's mesh is\n"
      "its real surface: an open vessel's inside counts, a sealed body has its outer skin only).\n"
      "Examples:\n"
      "  basin sense --object mug_round --out mug.pcd\n"
      "  basin sense --mesh scan.stl --scale 0.001 --azimuth 120 --noise 0.001 --seed 7 --out scan.ply");
  sub->add_option("--object", opts->object, "object name: the catalogue's or a real scanned mesh's (see basin objects --list)");
  sub->add_option("--mesh", opts->mesh, "a mesh file (OBJ, STL, PLY), metres after --scale, up along --up (default +z)");
  add_mesh_import_options(sub, &opts->import, "--mesh");
  sub->add_option("--azimuth", opts->camera.azimuth_deg, "camera azimuth, degrees about +z from +x")->capture_default_str();
  sub->add_option("--elevation", opts->camera.elevation_deg, "camera elevation above the table, degrees")->capture_default_str();
  sub->add_option("--distance", opts->camera.distance_m, "camera distance to the target, metres")->capture_default_str();
  sub->add_option("--width", opts->camera.width, "image width, pixels")->capture_default_str();
  sub->add_option("--height", opts->camera.height, "image height, pixels")->capture_default_str();
  sub->add_option("--fov", opts->camera.fov_y_deg, "vertical field of view, degrees")->capture_default_str();
  sub->add_option("--noise", opts->camera.noise_m, "standard deviation of the depth noise, metres")->capture_default_str();
  sub->add_option("--seed", opts->seed, "seed of the depth noise")->capture_default_str();
  sub->add_option("--out", opts->out, "output cloud, .pcd or .ply")->required();
  sub->callback([opts] { run_sense(*opts); });
}

}  // namespace basin::cli
