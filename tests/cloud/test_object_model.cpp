// The object model O (Eq. 12): equal weights, the σ_r rule, and the density it defines.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "basin/cloud/object_model.hpp"
#include "basin/cloud/sensor.hpp"
#include "basin/core/rng.hpp"
#include "shapes.hpp"

namespace basin::cloud {
namespace {

std::vector<density::Feature> gaussian_descriptors(std::size_t n, double sd1, double sd2, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<density::Feature> features(n);
  for (density::Feature& f : features) f.r = Eigen::Vector2d(rng.normal(10.0, sd1), rng.normal(-5.0, sd2));
  return features;
}

TEST(ObjectModel, DescriptorBandwidthFollowsTheScottSilvermanRule) {
  // For normal data both scale estimates (sd, IQR/1.349) recover the sd: σ_r ≈ ½(s1 + s2) K^(-1/6).
  const std::size_t k = 4096;
  const double expected = 0.5 * (8.0 + 4.0) * std::pow(static_cast<double>(k), -1.0 / 6.0);  // 1.5
  const double got = descriptor_bandwidth_from_spread(gaussian_descriptors(k, 8.0, 4.0, 1), 0.1);
  EXPECT_NEAR(got, expected, 0.05 * expected);
  // Outliers barely move it: the IQR term caps the scale.
  std::vector<density::Feature> outliers = gaussian_descriptors(k, 8.0, 4.0, 1);
  for (std::size_t i = 0; i < 40; ++i) outliers[i].r = Eigen::Vector2d(1e4, -1e4);
  EXPECT_NEAR(descriptor_bandwidth_from_spread(outliers, 0.1), expected, 0.1 * expected);
  // Identical descriptors (a plane) fall back to the floor.
  std::vector<density::Feature> flat(100);
  EXPECT_EQ(descriptor_bandwidth_from_spread(flat, 1.0), 1.0);
  EXPECT_THROW(descriptor_bandwidth_from_spread({}, 1.0), std::invalid_argument);
}

TEST(ObjectModel, FromASensedSphereHasEqualWeightsAndPeaksAtItsCurvature) {
  const double r = 0.03;
  Rng rng(2);
  const SensedCloud sensed = sense(test::sphere_mesh(r), CameraParams{}, rng);
  const ObjectModel model = make_object_model(sensed.cloud);
  ASSERT_GT(model.features.size(), 300u);
  ASSERT_EQ(model.density.size(), model.features.size());
  for (double w : model.density.weights()) EXPECT_DOUBLE_EQ(w, 1.0 / model.features.size());  // Eq. 12
  const density::Bandwidth& bandwidth = model.density.bandwidth();
  EXPECT_EQ(bandwidth.position, density::Bandwidth{}.position);
  EXPECT_EQ(bandwidth.kappa, density::Bandwidth{}.kappa);
  EXPECT_EQ(bandwidth.descriptor, descriptor_bandwidth_from_spread(model.features, 1.0));
  // The marginal over r is highest near the sphere's (33, 33) /m, far below at a plane's (0, 0).
  const double at_sphere = model.density.log_marginal_descriptor(Eigen::Vector2d(1 / r, 1 / r));
  EXPECT_GT(at_sphere, model.density.log_marginal_descriptor(Eigen::Vector2d(0, 0)) + 5.0);
  EXPECT_GT(at_sphere, model.density.log_marginal_descriptor(Eigen::Vector2d(2 / r, 2 / r)) + 5.0);
  // A feature of the model scores higher than the same feature moved 5 cm off the object.
  density::Feature off = model.features[model.features.size() / 2];
  const double on_surface = model.density.log_pdf(off);
  off.pose.position += Eigen::Vector3d(0.0, 0.0, 0.05);
  EXPECT_GT(on_surface, model.density.log_pdf(off) + 10.0);
}

TEST(ObjectModel, HalfTurnSymmetrisationAndOptions) {
  std::vector<density::Feature> features = gaussian_descriptors(50, 3.0, 3.0, 3);
  for (std::size_t i = 0; i < features.size(); ++i) features[i].pose.position = Eigen::Vector3d(0.01 * i, 0, 0);
  ObjectModelOptions options;
  options.symmetrise_half_turn = true;
  const ObjectModel twin = make_object_model(features, options);
  ASSERT_EQ(twin.features.size(), 100u);
  EXPECT_EQ(twin.density.size(), 100u);
  // Both frames of a feature score the same under the symmetrised model.
  const density::Feature f = features[7];
  EXPECT_NEAR(twin.density.log_pdf(f), twin.density.log_pdf(half_turn(f)), 1e-9);

  options = ObjectModelOptions{};
  options.descriptor_from_spread = false;
  options.bandwidth.descriptor = 3.5;
  EXPECT_EQ(make_object_model(features, options).density.bandwidth().descriptor, 3.5);
  options.bandwidth.descriptor = 0.0;
  EXPECT_THROW(make_object_model(features, options), std::invalid_argument);
  EXPECT_THROW(make_object_model(std::vector<density::Feature>{}, ObjectModelOptions{}), std::invalid_argument);
  PointCloud sparse;
  for (int i = 0; i < 20; ++i) sparse.points.emplace_back(0.1 * i, 0, 0);
  EXPECT_THROW(make_object_model(sparse), std::invalid_argument);
}

}  // namespace
}  // namespace basin::cloud
