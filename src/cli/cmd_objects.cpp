// `basin objects` — list the object catalogue; export an object's mesh.
//
//   basin objects --list [--set train|test|extra] [--json]
//   basin objects --export NAME --out FILE.obj|.ply|.stl [--shapes]
//   basin objects --mesh FILE [--scale S] [--up AXIS] [--density D] [--mass M] [--json]
//       what basin makes of a user's mesh: size, closed or shell, mass, rest pose, view coverage
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "basin/cloud/mesh.hpp"
#include "basin/cloud/sensor.hpp"
#include "basin/core/io.hpp"
#include "basin/objects/object.hpp"
#include "command.hpp"
#include "commands.hpp"

namespace basin::cli {
namespace {

struct ObjectsOptions {
  bool list = false;
  bool json = false;
  bool shapes = false;
  std::string set;
  std::string export_name;
  std::string out;
  std::string mesh;
  objects::MeshImport import;
};

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

void list_objects(const ObjectsOptions& o) {
  if (!o.set.empty() && o.set != "train" && o.set != "test" && o.set != "extra" && o.set != "dev" && o.set != "validation" &&
      o.set != "real")
    throw UsageError("--set must be train, test, extra, dev, validation or real, got '" + o.set + "'");
  const std::vector<std::string> names = o.set.empty()            ? objects::catalogue_names()
                                         : o.set == "validation" ? objects::validation_names()
                                         : o.set == "real"       ? real_object_names()
                                                                 : objects::catalogue_names(o.set);
  // a real scanned mesh is in no catalogue set (a mesh's set is "user"): it is listed as "real"
  auto set_of = [&o](const objects::Object& ob) { return o.set == "real" ? std::string("real") : ob.set; };
  if (o.json) {
    nlohmann::json all = nlohmann::json::array();
    for (const auto& name : names) {
      const objects::Object ob = named_object(name, PadFriction{}, "objects");
      const Eigen::Vector3d d = ob.dimensions();
      all.push_back({{"name", ob.name},
                     {"set", set_of(ob)},
                     {"sealed", ob.sealed},
                     {"description", ob.description},
                     {"grasp_types", ob.grasp_types},
                     {"material", ob.material},
                     {"dimensions_m", {d.x(), d.y(), d.z()}},
                     {"mass_kg", ob.mass_kg},
                     {"material_volume_m3", ob.material_volume_m3},
                     {"centre_of_mass_m", {ob.centre_of_mass.x(), ob.centre_of_mass.y(), ob.centre_of_mass.z()}},
                     {"wall_thickness_m", ob.wall_thickness_m},
                     {"triangles", ob.mesh.triangles.size()},
                     {"shapes", ob.shapes.size()}});
    }
    std::cout << all.dump(2) << "\n";
    return;
  }
  std::printf("%-20s %-6s %-6s %-23s %8s %6s %6s  %s\n", "name", "set", "body", "dimensions x y z (m)", "mass(kg)",
              "tris", "shapes", "grasps");
  for (const auto& name : names) {
    const objects::Object ob = named_object(name, PadFriction{}, "objects");
    const Eigen::Vector3d d = ob.dimensions();
    char dims[64];
    std::snprintf(dims, sizeof dims, "%.3f %.3f %.3f", d.x(), d.y(), d.z());
    std::printf("%-20s %-6s %-6s %-23s %8.3f %6zu %6zu  %s\n", ob.name.c_str(), set_of(ob).c_str(),
                ob.sealed ? "sealed" : "open", dims, ob.mass_kg, ob.mesh.triangles.size(), ob.shapes.size(),
                join(ob.grasp_types, ",").c_str());
  }
}

void export_object(const ObjectsOptions& o) {
  if (o.out.empty()) throw UsageError("--export needs --out FILE.obj|.ply|.stl");
  const std::string ext = file_extension(o.out);
  if (ext != ".obj" && ext != ".ply" && ext != ".stl")
    throw UsageError("--out must end in .obj, .ply or .stl, got '" + o.out + "'");
  const objects::Object ob = objects::make_object(o.export_name);  // unknown name: invalid_argument, exit 2
  cloud::TriangleMesh mesh;
  if (o.shapes) {
    for (const auto& s : ob.shapes) mesh.append(objects::shape_mesh(s));
  } else {
    mesh = ob.mesh;
  }
  cloud::save_mesh(o.out, mesh);
  std::cout << "wrote " << o.out << ": " << ob.name << (o.shapes ? " simulator shapes" : " mesh") << ", "
            << mesh.vertices.size() << " vertices, " << mesh.triangles.size() << " triangles (object frame, metres)\n";
}

// The import of a user mesh, as every command that takes --mesh will see it.
void inspect_mesh(const ObjectsOptions& o) {
  bool from_sidecar = false;  // the flags, or the mesh's FILE.json
  const objects::MeshImport import = mesh_import_with_sidecar(o.mesh, o.import, &from_sidecar);
  const objects::Object ob = objects::object_from_mesh(o.mesh, import);
  const Eigen::Vector3d d = ob.dimensions();
  const bool closed = objects::is_closed_and_consistent(ob.mesh);
  const double margin = objects::support_margin(ob);
  const cloud::TriangleMesh placed = objects::world_mesh(ob);
  const double coverage = cloud::visible_area_fraction(placed, objects::camera_looking_at(ob));
  const Eigen::Vector3d com = ob.table_T_object * ob.centre_of_mass;  // on the table
  if (o.json) {
    const nlohmann::json j{{"name", ob.name},
                           {"file", o.mesh},
                           {"scale", import.scale},
                           {"up", import.up},
                           {"import", from_sidecar ? nlohmann::json(mesh_import_sidecar_path(o.mesh)) : nlohmann::json("flags")},
                           {"closed", closed},
                           {"material", ob.material},
                           {"dimensions_m", {d.x(), d.y(), d.z()}},
                           {"mass_kg", ob.mass_kg},
                           {"material_volume_m3", ob.material_volume_m3},
                           {"centre_of_mass_on_table_m", {com.x(), com.y(), com.z()}},
                           {"support_margin_m", margin},
                           {"default_view_coverage", coverage},
                           {"triangles", ob.mesh.triangles.size()},
                           {"vertices", ob.mesh.vertices.size()}};
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("%s (%s): %zu vertices, %zu triangles\n", ob.name.c_str(), o.mesh.c_str(), ob.mesh.vertices.size(),
              ob.mesh.triangles.size());
  std::printf("  dimensions x y z: %.3f %.3f %.3f m (after scale %g, up %s%s)\n", d.x(), d.y(), d.z(), import.scale,
              import.up.c_str(),
              from_sidecar ? (", from " + mesh_import_sidecar_path(o.mesh)).c_str() : "");
  std::printf("  %s\n", ob.material.c_str());
  std::printf("  mass %.3f kg, centre of mass on the table (%.3f, %.3f, %.3f) m\n", ob.mass_kg, com.x(), com.y(), com.z());
  std::printf("  support margin %.3f m%s\n", margin,
              margin < 0 ? " (the centre of mass is outside the support: it topples from its rest pose)" : "");
  std::printf("  default view sees %.0f %% of its surface (the paper's test objects: under 30 %%)\n", 100.0 * coverage);
}

}  // namespace

void add_objects_command(CLI::App& app) {
  auto opts = std::make_shared<ObjectsOptions>();
  CLI::App* sub = app.add_subcommand("objects", "list the object catalogue; export an object's mesh");
  sub->footer(
      "Examples:\n"
      "  basin objects --list\n"
      "  basin objects --list --set test --json\n"
      "  basin objects --export colander --out colander.ply\n"
      "  basin objects --export mug_round --shapes --out mug_shapes.obj\n"
      "  basin objects --mesh scan.stl --scale 0.001 --up +y --mass 0.35\n"
      "Objects stand upright in their own frame: z up, bottom on z = 0, handle along +x.\n"
      "Sets: train (colander, saucepan); test (open vessels a single default view sees < 30 % of);\n"
      "extra (the rest: wide shallow objects and sealed bodies). A sealed body's mesh is its outer\n"
      "skin only; an open vessel's mesh includes its inside.");
  sub->add_flag("--list", opts->list,
                "list the catalogue: name, set, body (open vessel or sealed body), dimensions, mass, triangles, shapes, "
                "grasp types");
  sub->add_option("--set", opts->set, "with --list: only this set (train, test, extra, dev; validation: the training, extra and last three test objects; real: the real scanned meshes of data/objects/real)");
  sub->add_flag("--json", opts->json, "with --list: print JSON instead of a table");
  sub->add_option("--export", opts->export_name, "NAME: write this object's mesh to --out");
  sub->add_option("--out", opts->out, "output mesh file; the format follows the extension (.obj, .ply, .stl)");
  sub->add_flag("--shapes", opts->shapes, "with --export: write the simulator shapes (as one mesh) instead of the mesh");
  sub->add_option("--mesh", opts->mesh, "a user's mesh file (OBJ, STL, PLY): print what basin makes of it (size, mass, rest pose)");
  add_mesh_import_options(sub, &opts->import, "--mesh");
  sub->callback([opts] {
    if (int(opts->list) + int(!opts->export_name.empty()) + int(!opts->mesh.empty()) > 1)
      throw UsageError("objects: give one of --list, --export or --mesh");
    check_mesh_import_options(opts->import, !opts->mesh.empty(), "objects", "--mesh");
    if (opts->list) return list_objects(*opts);
    if (!opts->export_name.empty()) return export_object(*opts);
    if (!opts->mesh.empty()) return inspect_mesh(*opts);
    throw UsageError("objects: give --list, --export NAME --out FILE, or --mesh FILE (see basin objects --help)");
  });
}

}  // namespace basin::cli
