// The object model O of Eq. 12.
#include "basin/cloud/object_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "basin/cloud/io_detail.h"

namespace basin::cloud {
namespace {

/// Silverman's robust scale of one coordinate: min(std, IQR/1.349), std alone if IQR = 0.
double robust_scale(std::vector<double> values) {
  const double n = static_cast<double>(values.size());
  double mean = 0.0;
  for (double v : values) mean += v;
  mean /= n;
  double variance = 0.0;
  for (double v : values) variance += (v - mean) * (v - mean);
  const double sd = values.size() > 1 ? std::sqrt(variance / (n - 1.0)) : 0.0;
  std::sort(values.begin(), values.end());
  const auto quantile = [&](double q) {  // linear interpolation between order statistics
    const double position = q * (n - 1.0);
    const std::size_t lo = static_cast<std::size_t>(std::floor(position));
    const std::size_t hi = std::min(lo + 1, values.size() - 1);
    return values[lo] + (position - static_cast<double>(lo)) * (values[hi] - values[lo]);
  };
  const double iqr = quantile(0.75) - quantile(0.25);
  return iqr > 0.0 ? std::min(sd, iqr / 1.349) : sd;
}

}  // namespace

void ObjectModelOptions::validate() const {
  features.validate();
  if (!(bandwidth.position > 0.0 && std::isfinite(bandwidth.position)))
    throw std::invalid_argument("ObjectModelOptions: bandwidth.position must be positive, got " +
                                detail::format_double(bandwidth.position));
  if (!(bandwidth.kappa > 0.0 && std::isfinite(bandwidth.kappa)))
    throw std::invalid_argument("ObjectModelOptions: bandwidth.kappa must be positive, got " +
                                detail::format_double(bandwidth.kappa));
  if (!descriptor_from_spread && !(bandwidth.descriptor > 0.0 && std::isfinite(bandwidth.descriptor)))
    throw std::invalid_argument("ObjectModelOptions: bandwidth.descriptor must be positive, got " +
                                detail::format_double(bandwidth.descriptor));
  if (!(min_descriptor_bandwidth > 0.0 && std::isfinite(min_descriptor_bandwidth)))
    throw std::invalid_argument("ObjectModelOptions: min_descriptor_bandwidth must be positive, got " +
                                detail::format_double(min_descriptor_bandwidth));
}

double descriptor_bandwidth_from_spread(const std::vector<density::Feature>& features, double min_bandwidth) {
  if (features.empty()) throw std::invalid_argument("descriptor_bandwidth_from_spread: no features");
  if (!(min_bandwidth > 0.0 && std::isfinite(min_bandwidth)))
    throw std::invalid_argument("descriptor_bandwidth_from_spread: min_bandwidth must be positive, got " +
                                detail::format_double(min_bandwidth));
  std::vector<double> k1, k2;
  k1.reserve(features.size());
  k2.reserve(features.size());
  for (const density::Feature& f : features) {
    if (!f.r.allFinite()) throw std::invalid_argument("descriptor_bandwidth_from_spread: a descriptor is not finite");
    k1.push_back(f.r[0]);
    k2.push_back(f.r[1]);
  }
  const double scale = 0.5 * (robust_scale(std::move(k1)) + robust_scale(std::move(k2)));
  const double k = static_cast<double>(features.size());
  return std::max(min_bandwidth, scale * std::pow(k, -1.0 / 6.0));
}

ObjectModel make_object_model(std::vector<density::Feature> features, const ObjectModelOptions& options) {
  options.validate();
  if (features.empty()) throw std::invalid_argument("make_object_model: no features");
  density::Bandwidth bandwidth = options.bandwidth;
  if (options.descriptor_from_spread)
    bandwidth.descriptor = descriptor_bandwidth_from_spread(features, options.min_descriptor_bandwidth);
  if (options.symmetrise_half_turn) {
    const std::size_t n = features.size();
    features.reserve(2 * n);
    for (std::size_t i = 0; i < n; ++i) features.push_back(half_turn(features[i]));
  }
  density::FeatureDensity density(features, bandwidth, options.truncation);  // Eq. 12: w_j = 1/K_O
  return ObjectModel{std::move(features), std::move(density)};
}

ObjectModel make_object_model(const PointCloud& cloud, const ObjectModelOptions& options) {
  options.validate();
  std::vector<density::Feature> features = compute_features(cloud, options.features);
  if (features.empty())
    throw std::invalid_argument("make_object_model: the cloud (" + std::to_string(cloud.points.size()) +
                                " points) gives no feature at radius " + detail::format_double(options.features.radius) +
                                " m with at least " + std::to_string(options.features.min_neighbours) + " neighbours");
  return make_object_model(std::move(features), options);
}

}  // namespace basin::cloud
