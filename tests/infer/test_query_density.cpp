// Query densities (Alg. 1, Eq. 18): the sampler against the density module's own
// conditional and marginal, the composition v ∘ u on an analytic flat patch, truncation and
// fallback against brute-force sums, the Jet gradient against finite differences, and
// determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <ceres/jet.h>

#include "basin/density/kernels.hpp"
#include "basin/infer/query_density.hpp"
#include "tiny_hand.hpp"

namespace basin::infer {
namespace {

using testing::brute_log_pose_density;

Eigen::Quaterniond random_rotation(Rng& rng) {
  Eigen::Vector4d v = rng.normal_vector<4>().normalized();
  return Eigen::Quaterniond(v[3], v[0], v[1], v[2]);
}

density::FeatureDensity random_feature_density(Rng& rng, int n) {
  std::vector<density::Feature> k(n);
  std::vector<double> w(n);
  for (int j = 0; j < n; ++j) {
    k[j].pose = Pose(0.02 * rng.normal_vector<3>(), random_rotation(rng));
    k[j].r = Eigen::Vector2d(rng.uniform(-20, 20), rng.uniform(-20, 20));
    w[j] = rng.uniform(0.1, 1.0);
  }
  density::Bandwidth bw;
  bw.position = 0.004;
  bw.kappa = 150;
  bw.descriptor = 3.0;
  return density::FeatureDensity(k, w, bw);
}

/// Features on the plane z = 0, |x|, |y| ≤ 5 cm every 5 mm, frame = identity (normal +z),
/// flat (r = 0).
cloud::ObjectModel flat_patch() {
  std::vector<density::Feature> f;
  for (int i = -10; i <= 10; ++i)
    for (int j = -10; j <= 10; ++j) {
      density::Feature x;
      x.pose = Pose(Eigen::Vector3d(0.005 * i, 0.005 * j, 0.0), Eigen::Quaterniond::Identity());
      f.push_back(x);
    }
  return cloud::make_object_model(f, {});
}

/// A contact model with two kernels: A, the link 2 cm above a flat feature turned half a turn
/// about x (facing down), r = (0, 0); B, 5 cm above a feature of curvature (60, 0).
learn::ContactModel two_kernel_contact_model() {
  std::vector<density::Feature> k(2);
  k[0].pose = Pose(Eigen::Vector3d(0, 0, 0.02), Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX())));
  k[0].r = Eigen::Vector2d(0, 0);
  k[1].pose = Pose(Eigen::Vector3d(0, 0, 0.05), Eigen::Quaterniond::Identity());
  k[1].r = Eigen::Vector2d(60, 0);
  density::Bandwidth bw;
  bw.position = 0.001;
  bw.kappa = 1000;
  bw.descriptor = 2.0;
  return learn::ContactModel{1, "tip", 2, {1.0, 1.0}, density::FeatureDensity(k, {1.0, 1.0}, bw)};
}

/// A contact-model-like density: clusters of descriptors (σ 4 /m) far apart (100 /m), log
/// weights spread over 3 nats, σ_r = 3: most kernels are far from any one descriptor.
density::FeatureDensity clustered_feature_density(Rng& rng, int n) {
  std::vector<density::Feature> k(n);
  std::vector<double> w(n);
  const Eigen::Vector2d centres[3] = {{0, 0}, {100, -10}, {40, 60}};
  for (int j = 0; j < n; ++j) {
    k[j].pose = Pose(0.02 * rng.normal_vector<3>(), random_rotation(rng));
    k[j].r = centres[j % 3] + 4.0 * rng.normal_vector<2>();
    w[j] = std::exp(rng.uniform(-3, 0));
  }
  density::Bandwidth bw;
  bw.position = 0.004;
  bw.kappa = 150;
  bw.descriptor = 3.0;
  return density::FeatureDensity(k, w, bw);
}

/// select against the full scan (the same kernel and value, bit for bit) and against the
/// density module's marginal and conditional weights, at descriptor r and uniforms u.
void check_conditional(const density::FeatureDensity& fd, const DescriptorConditional& conditional,
                       const Eigen::Vector2d& r, const std::vector<double>& uniforms, std::size_t* evaluated_out) {
  const std::vector<double> p = fd.conditional_weights(r);
  std::vector<double> cumulative;  // in the conditional's order
  double running = 0;
  for (std::uint32_t k : conditional.order()) cumulative.push_back(running += p[k]);
  for (double u : uniforms) {
    std::size_t j = 0, j_full = 0, evaluated = 0;
    const double v = conditional.select(r, u, &j, &evaluated);
    const double v_full = conditional.select_full_scan(r, u, &j_full);
    ASSERT_EQ(j, j_full) << "r = " << r.transpose() << ", u = " << u;
    ASSERT_EQ(v, v_full) << "r = " << r.transpose();
    EXPECT_NEAR(v, fd.log_marginal_descriptor(r), 1e-11 * std::max(1.0, std::abs(v))) << r.transpose();
    // The chosen kernel's interval of the conditional's CDF holds u (up to rounding).
    const std::size_t i = static_cast<std::size_t>(
        std::find(conditional.order().begin(), conditional.order().end(), j) - conditional.order().begin());
    ASSERT_LT(i, cumulative.size());
    EXPECT_LE(i > 0 ? cumulative[i - 1] : 0.0, u + 1e-9) << r.transpose() << " u " << u;
    EXPECT_GE(cumulative[i], u - 1e-9) << r.transpose() << " u " << u;
    EXPECT_GT(p[j], 0.0);
    *evaluated_out = evaluated;
  }
}

TEST(DescriptorConditional, RestrictedEqualsTheFullScanAndTheModulesConditional) {
  Rng rng(11);
  for (int set = 0; set < 2; ++set) {
    const density::FeatureDensity fd = set == 0 ? random_feature_density(rng, 60) : clustered_feature_density(rng, 600);
    const DescriptorConditional conditional(fd);
    ASSERT_EQ(conditional.order().size(), fd.size());
    std::vector<double> uniforms = {0.0, 0.5, std::nextafter(1.0, 0.0)};
    for (int i = 0; i < 5; ++i) uniforms.push_back(rng.uniform());
    std::size_t fewer = 0, tested = 0, evaluated = 0;
    for (int i = 0; i < 300; ++i) {
      // Near the kernels, between clusters (empty cells), and far from everything.
      const double scale = i < 200 ? 40.0 : i < 280 ? 150.0 : 3000.0;
      const Eigen::Vector2d r(rng.uniform(-scale, scale) + 40, rng.uniform(-scale, scale) + 20);
      check_conditional(fd, conditional, r, uniforms, &evaluated);
      ++tested;
      fewer += evaluated < conditional.slots();
      // Every kernel within kNegligible (40) nats of the largest term is evaluated.
      const std::vector<double> p = fd.conditional_weights(r);
      const double top = *std::max_element(p.begin(), p.end());
      std::size_t needed = 0;
      for (double x : p) needed += x > std::exp(-40.0) * top;
      EXPECT_GE(evaluated, needed);
    }
    if (set == 1) {
      EXPECT_GT(fewer, tested / 2) << "the cells skip most of the far clusters";
    }
  }
  EXPECT_THROW(DescriptorConditional(random_feature_density(rng, 5)).select(Eigen::Vector2d(NAN, 0), 0.5, nullptr),
               std::invalid_argument);
}

TEST(DescriptorConditional, SampleIsTheSelectedKernelsPoseDraw) {
  Rng rng(12);
  const density::FeatureDensity fd = clustered_feature_density(rng, 90);
  const DescriptorConditional conditional(fd);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector2d r(rng.uniform(-20, 120), rng.uniform(-20, 70));
    Rng pa(100 + i), pb(100 + i);
    density::FastRng a(pa), b(pb);
    Pose u;
    const double log_m = conditional.sample(r, a, &u);
    std::size_t j = 0;
    EXPECT_EQ(log_m, conditional.select(r, b.uniform(), &j));
    const Pose& c = fd.kernels()[j].pose;
    const double n0 = density::sample_standard_normal(b), n1 = density::sample_standard_normal(b),
                 n2 = density::sample_standard_normal(b);
    EXPECT_EQ(u.position, c.position + fd.bandwidth().position * Eigen::Vector3d(n0, n1, n2));
    EXPECT_EQ(u.rotation.coeffs(), density::ThetaSampler(fd.bandwidth().kappa).sample(c.rotation, b).coeffs());
    EXPECT_EQ(a.bits(), b.bits()) << "the same number of draws";
  }
}

TEST(QueryDensity, OneSampleIsTheFeatureComposedWithTheConditionalDraw) {
  const cloud::ObjectModel object = flat_patch();
  const learn::ContactModel contact = two_kernel_contact_model();
  const DescriptorConditional conditional(contact.density);
  const ObjectSampler sampler(object.density);
  for (int i = 0; i < 20; ++i) {
    Rng pa(7 + i), pb(7 + i);
    density::FastRng a(pa), b(pb);
    double log_w = 0;
    const Pose s = sample_query_kernel(conditional, sampler, a, &log_w);
    const density::Feature x = sampler.sample(b);                   // (v̂, r̂) ~ O
    Pose u;
    const double log_m = conditional.sample(x.r, b, &u);            // û ~ M(u | r̂)
    const Pose expected = (x.pose * u).normalized();                // ŝ = v̂ ∘ û
    EXPECT_EQ(s.position, expected.position);
    EXPECT_EQ(s.rotation.coeffs(), expected.rotation.coeffs());
    EXPECT_EQ(log_w, log_m);
    EXPECT_NEAR(log_w, contact.density.log_marginal_descriptor(x.r), 1e-10);  // w = M(r̂)
  }
}

TEST(QueryDensity, FlatPatchPutsTheLinkAtTheModelsOffsetAboveThePlane) {
  // Analytic composition: every feature frame is the identity at z = 0 (± the object
  // model's 5 mm / κ = 200 kernel), the contact model's only matching kernel puts the link
  // 2 cm along the normal, facing down: Q's kernels lie at z ≈ 0.02 with orientation
  // Rot(x, π); the curvature-60 kernel is never chosen (r̂ ≈ 0 ± 1 /m).
  const cloud::ObjectModel object = flat_patch();
  const learn::ContactModel contact = two_kernel_contact_model();
  QueryOptions o;
  o.kernels = 4000;
  o.negligible_mass = 0;  // keep every sample (the default drops up to e^{−n²/2} of the weight)
  Rng rng(3);
  const QueryDensity q = make_query_density(contact, object, o, rng);
  EXPECT_EQ(q.link(), 1);
  EXPECT_EQ(q.link_name(), "tip");
  ASSERT_EQ(q.size(), 4000u);
  const Eigen::Quaterniond down(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  double mean_z = 0, mean_x = 0, var_z = 0, far = 0;
  const auto& k = q.density().kernels();
  const auto& w = q.density().weights();
  for (std::size_t j = 0; j < k.size(); ++j) {
    mean_z += w[j] * k[j].position.z();
    mean_x += w[j] * k[j].position.x();
    if (rotation_angle(k[j].rotation, down) > 0.7) far += w[j];  // > 4.5 × the spread (≈ 0.155 rad)
  }
  for (std::size_t j = 0; j < k.size(); ++j) var_z += w[j] * std::pow(k[j].position.z() - mean_z, 2);
  EXPECT_NEAR(mean_z, 0.02, 0.0005);
  EXPECT_NEAR(mean_x, 0.0, 0.002);
  // z spread: the object's 5 mm, the model's 1 mm and the tilt (κ = 200) of the 2 cm arm.
  EXPECT_GT(std::sqrt(var_z), 0.0045);
  EXPECT_LT(std::sqrt(var_z), 0.0065);
  EXPECT_LT(far, 0.01);
  // Nothing near the curvature-60 kernel's offset (5 cm up, upright).
  for (const Pose& s : k) EXPECT_LT(s.position.z(), 0.045);
  // The weights are M(r̂): all r̂ near 0, so they are nearly equal.
  EXPECT_GT(q.effective_sample_size(), 0.8 * 4000);
}

TEST(QueryDensity, NegligibleKernelsAreDroppedWithinTheCutOffsBound) {
  // A contact model whose curvature (3, 0) /m with σ_r = 0.3 sits in the tail of the flat
  // patch's r̂ ~ N(0, 1): Alg. 1's weights span many orders of magnitude.
  const cloud::ObjectModel object = flat_patch();
  learn::ContactModel contact = two_kernel_contact_model();
  std::vector<density::Feature> k = contact.density.kernels();
  k[0].r = Eigen::Vector2d(3, 0);
  density::Bandwidth bw = contact.density.bandwidth();
  bw.descriptor = 0.3;
  contact.density = density::FeatureDensity(k, {1.0, 1.0}, bw);
  QueryOptions all, some;
  all.kernels = some.kernels = 3000;
  all.negligible_mass = 0;
  Rng a(21), b(21);
  const QueryDensity q_all = make_query_density(contact, object, all, a);
  const QueryDensity q = make_query_density(contact, object, some, b);
  const double n_cut = some.cutoff_sigmas;  // the default cut-off; δ = e^{−n²/2} follows it
  const double delta = std::exp(-0.5 * n_cut * n_cut);
  ASSERT_EQ(q_all.size(), 3000u);
  EXPECT_LT(q.size(), 2900u) << "some kernels carry (together) less than e^{-n^2/2} of the weight";
  // The dropped weight: the kernels of q_all missing from q.
  double kept = 0;
  std::size_t i = 0;
  for (std::size_t j = 0; j < q_all.size() && i < q.size(); ++j)
    if (q_all.density().kernels()[j].position == q.density().kernels()[i].position) {
      kept += q_all.density().weights()[j];
      ++i;
    }
  EXPECT_EQ(i, q.size());
  EXPECT_LE(1 - kept, delta * (1 + 1e-9));
  // The densities differ by at most δ sup K (plus both truncations) and the 1/(1 − δ) factor.
  // sup K for σ_p = 1 mm, κ = 1000 (the contact model's bandwidth); I1(1000) overflows a
  // double, so Θ's peak comes from the density module's log-domain constant.
  const double sup_k = std::exp(-1.5 * std::log(2 * M_PI * 1e-6) + density::log_c4(1000) + density::log_cosh(1000));
  Rng rng(2);
  for (int n = 0; n < 50; ++n) {
    const Pose s = q_all.density().sample(rng);
    const double pa = std::exp(q_all.log_pdf(s)), pq = std::exp(q.log_pdf(s));
    EXPECT_LE(std::abs(pa - pq), (delta + 2 * std::exp(-0.5 * n_cut * n_cut)) * sup_k + delta * pa / (1 - delta)) << n;
  }
}

TEST(QueryDensity, TruncatedEvaluationAndFallbackAgreeWithBruteForce) {
  Rng rng(5);
  std::vector<Pose> kernels;
  std::vector<double> weights;
  for (int j = 0; j < 300; ++j) {
    kernels.push_back(Pose(Eigen::Vector3d(rng.uniform(0, 0.03), rng.uniform(0, 0.03), rng.uniform(0, 0.03)),
                           random_rotation(rng)));
    weights.push_back(rng.uniform(0.01, 1.0));
  }
  QueryOptions o;
  o.fallback_kernels = 64;
  const double sigma = 0.005, kappa = 200;
  const QueryDensity q(kernels, weights, sigma, kappa, 0, "link", o);
  // Near the kernels: 0 ≤ Q − Q_n ≤ e^{−n²/2} sup K, n the default cut-off.
  const double n_cut = o.cutoff_sigmas;
  const double sup_k = std::exp(-1.5 * std::log(2 * M_PI * sigma * sigma) +
                                testing::brute_log_theta(Eigen::Quaterniond::Identity(), Eigen::Quaterniond::Identity(), kappa));
  for (int i = 0; i < 100; ++i) {
    const Pose s = q.density().sample(rng);
    const double exact = brute_log_pose_density(kernels, weights, sigma, kappa, s);
    const double v = q.log_pdf(s);
    ASSERT_TRUE(std::isfinite(v));
    const double gap = std::exp(exact) - std::exp(v);
    EXPECT_GE(gap, -1e-9 * std::exp(exact));
    EXPECT_LE(gap, std::exp(-0.5 * n_cut * n_cut) * sup_k * (1 + 1e-9));
  }
  // Far from every kernel: the truncated Q is 0 and the value is the exact sum over the
  // fallback's subsample (equal weights).
  const Pose far(Eigen::Vector3d(0.2, 0.2, 0.2), random_rotation(rng));
  EXPECT_EQ(q.density().log_pdf(far), -INFINITY);
  const double v = q.log_pdf(far);
  ASSERT_TRUE(std::isfinite(v));
  ASSERT_EQ(q.fallback().size(), 64u);
  const std::vector<double> equal(64, 1.0);
  EXPECT_NEAR(v, brute_log_pose_density(q.fallback().kernels(), equal, sigma, kappa, far), 1e-9 * std::abs(v));
  // The true density there is below the cut-off bound, and so is the fallback's value.
  EXPECT_LT(std::exp(brute_log_pose_density(kernels, weights, sigma, kappa, far)), std::exp(-12.5) * sup_k);
  EXPECT_LT(std::exp(v), std::exp(-12.5) * sup_k);
}

TEST(QueryDensity, FallbackIsASystematicResampleByWeight) {
  Rng rng(8);
  std::vector<Pose> kernels;
  std::vector<double> weights;
  for (int j = 0; j < 40; ++j) {
    kernels.push_back(Pose(Eigen::Vector3d(0.01 * j, 0, 0), Eigen::Quaterniond::Identity()));
    weights.push_back(rng.uniform(0.1, 3.0));
  }
  QueryOptions o;
  o.fallback_kernels = 25;
  const QueryDensity q(kernels, weights, 0.005, 200, 0, "l", o);
  double total = 0;
  for (double w : weights) total += w;
  std::vector<int> count(40, 0);
  for (const Pose& k : q.fallback().kernels()) ++count[static_cast<std::size_t>(std::lround(k.position.x() / 0.01))];
  for (int j = 0; j < 40; ++j) {
    const double expected = 25 * weights[static_cast<std::size_t>(j)] / total;
    EXPECT_GE(count[static_cast<std::size_t>(j)], std::floor(expected) - 1e-9) << j;
    EXPECT_LE(count[static_cast<std::size_t>(j)], std::ceil(expected) + 1e-9) << j;
  }
}

TEST(QueryDensity, VectorGradientEqualsTheJetGradient) {
  // The vector code's value and gradient against automatic differentiation of the templated
  // path: near kernels, on the cut-off sphere, far away (the fallback), and at κ = 2 where the
  // antipodal halves matter.
  Rng rng(10);
  for (double kappa : {200.0, 2.0}) {
    std::vector<Pose> kernels;
    std::vector<double> weights;
    for (int j = 0; j < 5000; ++j) {
      const Eigen::Vector3d d = rng.unit_vector();
      kernels.push_back(Pose(0.05 * d, random_rotation(rng)));
      weights.push_back(rng.uniform(0.01, 1.0));
    }
    const QueryDensity q(kernels, weights, 0.005, kappa, 0, "l", QueryOptions{});
    int compared = 0;
    for (int i = 0; i < 300; ++i) {
      const Pose& c = kernels[rng.index(kernels.size())];
      Pose s;
      if (i % 3 == 0) s = Pose(c.position + 0.004 * rng.normal_vector<3>(), c.rotation);
      else if (i % 3 == 1) s = Pose(c.position + 0.025 * rng.unit_vector(), random_rotation(rng));
      else s = Pose(c.position * 3.0, random_rotation(rng));  // far: the fallback
      Eigen::Matrix<double, 7, 1> g, g_ref;
      const double v = q.log_pdf_gradient(s.position, s.rotation, g);
      const double v_ref = q.log_pdf_gradient_reference(s.position, s.rotation, g_ref);
      ASSERT_TRUE(std::isfinite(v_ref));
      EXPECT_NEAR(v, v_ref, 1e-12 * std::max(1.0, std::abs(v_ref))) << "kappa " << kappa << ", point " << i;
      EXPECT_NEAR(v, q.log_pdf(s), 1e-12 * std::max(1.0, std::abs(v))) << "kappa " << kappa << ", point " << i;
      const double scale = std::max(1.0, g_ref.cwiseAbs().maxCoeff());
      for (int k = 0; k < 7; ++k) EXPECT_NEAR(g[k], g_ref[k], 1e-10 * scale) << "kappa " << kappa << ", point " << i << ", component " << k;
      ++compared;
    }
    EXPECT_EQ(compared, 300);
  }
}

TEST(QueryDensity, JetPathAndGradientMatchValuesAndFiniteDifferences) {
  Rng rng(9);
  std::vector<Pose> kernels;
  for (int j = 0; j < 100; ++j)
    kernels.push_back(Pose(Eigen::Vector3d(rng.uniform(0, 0.02), rng.uniform(0, 0.02), 0), random_rotation(rng)));
  QueryOptions o;
  o.fallback_kernels = 32;
  const QueryDensity q(kernels, std::vector<double>(100, 1.0), 0.005, 100, 0, "l", o);
  using J = ceres::Jet<double, 7>;
  std::vector<Pose> points;
  for (int i = 0; i < 10; ++i) points.push_back(q.density().sample(rng));                         // near
  for (int i = 0; i < 3; ++i) points.push_back(Pose(Eigen::Vector3d(0.3, -0.1, 0.2 + 0.01 * i), random_rotation(rng)));  // far
  for (const Pose& s : points) {
    Eigen::Matrix<double, 7, 1> g;
    const double v = q.log_pdf_gradient(s.position, s.rotation, g);
    EXPECT_NEAR(v, q.log_pdf(s), 1e-12 * std::max(1.0, std::abs(v)));
    const Eigen::Matrix<J, 3, 1> pj = s.position.cast<J>();
    const Eigen::Quaternion<J> qj = s.rotation.cast<J>();
    EXPECT_NEAR(q.log_pdf(pj, qj).a, v, 1e-12 * std::max(1.0, std::abs(v)));
    // Central differences in (p, q ∈ R^4 as given).
    Eigen::Matrix<double, 7, 1> y;
    y << s.position, s.rotation.coeffs();  // x, y, z, qx, qy, qz, qw
    for (int k = 0; k < 7; ++k) {
      const double h = k < 3 ? 1e-7 : 1e-7;
      Eigen::Matrix<double, 7, 1> yp = y, ym = y;
      yp[k] += h;
      ym[k] -= h;
      auto f = [&](const Eigen::Matrix<double, 7, 1>& z) {
        return q.log_pdf(Eigen::Vector3d(z[0], z[1], z[2]), Eigen::Quaterniond(z[6], z[3], z[4], z[5]));
      };
      const double fd = (f(yp) - f(ym)) / (2 * h);
      EXPECT_NEAR(g[k], fd, 1e-4 * std::max(1.0, std::abs(fd))) << "component " << k;
    }
  }
}

learn::GraspModels tiny_models() {
  learn::GraspModels m;
  m.joint_names = {"tip_joint"};
  const learn::ContactModel c = two_kernel_contact_model();
  for (int t = 0; t < 2; ++t) {
    learn::TypeModel type;
    type.name = t == 0 ? "a" : "b";
    for (int e = 0; e < 2; ++e) {
      learn::ExampleModel ex;
      ex.index = e;
      for (int k = 0; k <= e; ++k) ex.contact_models.push_back(c);
      type.examples.push_back(ex);
    }
    m.types.push_back(type);
  }
  return m;
}

TEST(QueryDensities, OnePerContactModelIndependentOfThreadsAndOrder) {
  const learn::GraspModels models = tiny_models();
  const cloud::ObjectModel object = flat_patch();
  QueryOptions o;
  o.kernels = 300;
  o.threads = 1;
  const QueryDensitySet one = make_query_densities(models, object, o, 42);
  o.threads = 3;
  const QueryDensitySet three = make_query_densities(models, object, o, 42);
  const QueryDensitySet other = make_query_densities(models, object, o, 43);
  ASSERT_EQ(one.size(), 2u);
  for (std::size_t t = 0; t < 2; ++t) {
    ASSERT_EQ(one[t].size(), 2u);
    for (std::size_t e = 0; e < 2; ++e) {
      ASSERT_EQ(one[t][e].size(), e + 1);
      for (std::size_t k = 0; k <= e; ++k) {
        const auto& a = one[t][e][k].density().kernels();
        const auto& b = three[t][e][k].density().kernels();
        ASSERT_EQ(a.size(), b.size());
        for (std::size_t j = 0; j < a.size(); ++j) {
          ASSERT_EQ(a[j].position, b[j].position);
          ASSERT_EQ(a[j].rotation.coeffs(), b[j].rotation.coeffs());
        }
        // Density (t, e, k) draws from Rng(seed).split(t).split(e).split(k).
        Rng r = Rng(42).split(t).split(e).split(k);
        const QueryDensity alone = make_query_density(models.types[t].examples[e].contact_models[k], object, o, r);
        ASSERT_EQ(alone.size(), a.size());
        for (std::size_t j = 0; j < a.size(); ++j) {
          ASSERT_EQ(alone.density().kernels()[j].position, a[j].position);
          ASSERT_EQ(alone.density().kernels()[j].rotation.coeffs(), a[j].rotation.coeffs());
          ASSERT_EQ(alone.density().weights()[j], one[t][e][k].density().weights()[j]);
          ASSERT_EQ(three[t][e][k].density().weights()[j], one[t][e][k].density().weights()[j]);
        }
        EXPECT_NE(other[t][e][k].density().kernels().front().position, a.front().position);
      }
    }
  }
}

TEST(QueryOptions, RejectsBadValues) {
  QueryOptions o;
  EXPECT_NO_THROW(o.validate());
  o.kernels = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.cutoff_sigmas = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.fallback_kernels = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.threads = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace basin::infer
