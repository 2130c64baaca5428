// `basin features`: surface features of a cloud to CSV.
#include <charconv>
#include <iostream>
#include <memory>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "basin/cloud/features.hpp"
#include "basin/cloud/mesh.hpp"
#include "basin/core/io.hpp"
#include "command.hpp"
#include "commands.hpp"

namespace basin::cli {
namespace {

struct FeaturesArgs {
  std::string cloud;
  std::string out;
  cloud::FeatureOptions options;
};

void run_features(const FeaturesArgs& args) {
  args.options.validate();  // std::invalid_argument → exit 2
  const cloud::PointCloud input = cloud::load_cloud(args.cloud);
  const std::vector<cloud::SurfacePoint> points = cloud::compute_surface_points(input, args.options);
  if (points.empty()) {
    std::ostringstream what;
    what << args.cloud << ": no point has " << args.options.min_neighbours << " neighbours within "
         << args.options.radius << " m; try a larger --feature-radius";
    throw std::runtime_error(what.str());
  }
  write_file_atomic(args.out, [&](std::ostream& out) {
    out << "x,y,z,nx,ny,nz,k1,k2,qw,qx,qy,qz\n";
    std::string row;
    char buffer[32];
    for (const cloud::SurfacePoint& p : points) {
      const density::Feature f = p.feature();
      const Eigen::Quaterniond& q = f.pose.rotation;
      const double values[12] = {p.position.x(), p.position.y(), p.position.z(), p.normal.x(), p.normal.y(),
                                 p.normal.z(),   p.k1,           p.k2,           q.w(),        q.x(),
                                 q.y(),          q.z()};
      row.clear();
      for (int k = 0; k < 12; ++k) {  // shortest text that reads back exactly
        if (k > 0) row += ',';
        row.append(buffer, std::to_chars(buffer, buffer + sizeof(buffer), values[k]).ptr);
      }
      row += '\n';
      out << row;
    }
  });
  std::cout << "basin features: " << points.size() << " features from " << input.points.size() << " points (radius "
            << args.options.radius << " m";
  if (args.options.voxel > 0) std::cout << ", voxel " << args.options.voxel << " m";
  std::cout << ") -> " << args.out << "\n";
}

}  // namespace

void add_features_command(CLI::App& app) {
  auto args = std::make_shared<FeaturesArgs>();
  CLI::App* sub = app.add_subcommand(
      "features",
      "surface features of a cloud to CSV: one row per feature, columns x,y,z (m), nx,ny,nz (unit normal "
      "towards the viewpoint), k1,k2 (principal curvatures, 1/m, k1 >= k2, convex > 0), qw,qx,qy,qz (frame: "
      "x = k1 direction, y = normal x k1 direction, z = normal)");
  sub->add_option("--cloud", args->cloud, "input cloud (.pcd or .ply)")->required();
  sub->add_option("--out", args->out, "output CSV file (written atomically)")->required();
  sub->add_option("--feature-radius", args->options.radius, "surface-feature neighbourhood radius, m (as learn --feature-radius)")->capture_default_str();
  sub->add_option("--voxel", args->options.voxel, "one query point per voxel of this size in metres; 0 = every point")
      ->capture_default_str();
  sub->add_option("--min-neighbours", args->options.min_neighbours, "fewest neighbours for a feature (>= 6)")
      ->capture_default_str();
  sub->callback([args] { run_features(*args); });
}

}  // namespace basin::cli
