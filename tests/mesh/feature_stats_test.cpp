// Normalisation statistics: the padded per-mesh rule by hand, and the
// reference's cached values on the real training splits.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "geograd/core/parallel.h"
#include "geograd/mesh/feature_stats.h"
#include "geograd/models/dataset.h"
#include "mesh/mesh_fixtures.h"

namespace geograd::mesh {
namespace {

using geograd::testing::expect_error;
using geograd::testing::shared_dataset;

TEST(FeatureStats, PaddedMeanAndPopulationStdByHand) {
  // Two edges padded to four rows: channel c holds (c+1, c+3, 0, 0).
  const std::vector<double> f = {1, 2, 3, 4, 5, 3, 4, 5, 6, 7};
  double mean[5], std[5];
  padded_mean_std(f, 4, "m", mean, std);
  for (int c = 0; c < 5; ++c) {
    const double a = c + 1, b = c + 3, m = (a + b) / 4;
    EXPECT_NEAR(mean[c], m, 1e-15);
    EXPECT_NEAR(std[c], std::sqrt(((a - m) * (a - m) + (b - m) * (b - m) + 2 * m * m) / 4), 1e-15);
  }
  expect_error<Error>([&] { padded_mean_std(f, 1, "big.obj", mean, std); },
                      {"big.obj", "2 edges is more than ninput_edges = 1"});
}

TEST(FeatureStats, NormalisedPaddingIsMinusMeanOverStd) {
  FeatureStats s;
  s.ninput_edges = 3;
  s.mean = {1, 2, 3, 4, 5};
  s.std = {2, 2, 2, 2, 2};
  const std::vector<float> out = standardize_features({3, 4, 5, 6, 7}, s, "m");
  ASSERT_EQ(out.size(), 15u);
  for (int c = 0; c < 5; ++c) {
    EXPECT_EQ(out[c], 1.0f);
    EXPECT_EQ(out[5 + c], static_cast<float>(-s.mean[c] / 2));
    EXPECT_EQ(out[10 + c], static_cast<float>(-s.mean[c] / 2));
  }
  s.std[2] = 0;
  expect_error<Error>([&] { standardize_features({3, 4, 5, 6, 7}, s, "m"); }, {"channel 2 has std 0"});
}

std::vector<std::string> paths(const models::Dataset& d) {
  std::vector<std::string> out;
  for (const models::Sample& s : d.samples) out.push_back(s.path);
  return out;
}

void expect_stats(const FeatureStats& s, const std::array<double, 5>& mean, const std::array<double, 5>& std,
                  double tol) {
  double worst = 0;
  for (int c = 0; c < 5; ++c) {
    EXPECT_NEAR(s.mean[c], mean[c], tol) << "mean channel " << c;
    EXPECT_NEAR(s.std[c], std[c], tol) << "std channel " << c;
    worst = std::max({worst, std::abs(s.mean[c] - mean[c]), std::abs(s.std[c] - std[c])});
  }
  std::printf("[ stats    ] mean %.5f %.5f %.5f %.5f %.5f  std %.5f %.5f %.5f %.5f %.5f  (largest difference %.1e)\n",
              s.mean[0], s.mean[1], s.mean[2], s.mean[3], s.mean[4], s.std[0], s.std[1], s.std[2], s.std[3], s.std[4],
              worst);
}

// The reference's mean_std_cache.p values for human_seg, given to
// 5 decimals; we match them to the last digit (within the table's rounding).
TEST(FeatureStats, HumanSegTrainMatchesTheReferenceCache) {
  const std::string root = shared_dataset("human_seg");
  if (root.empty()) GTEST_SKIP() << "shared data not found under " << GEOGRAD_SHARED_DATA;
  const FeatureStats s = compute_feature_stats(paths(models::list_segmentation(root, "train")), 2280);
  EXPECT_EQ(s.meshes, 381);
  expect_stats(s, {1.67182, 1.37970, 1.48224, 0.81004, 1.16535}, {0.21194, 0.21440, 0.22720, 0.55405, 0.79802},
               1e-5);
}

TEST(FeatureStats, CosegAliensTrainMatchesTheReferenceCache) {
  const std::string root = shared_dataset("coseg_aliens");
  if (root.empty()) GTEST_SKIP() << "shared data not found under " << GEOGRAD_SHARED_DATA;
  const FeatureStats s = compute_feature_stats(paths(models::list_segmentation(root, "train")), 2280);
  EXPECT_EQ(s.meshes, 169);
  expect_stats(s, {2.37236, 0.88538, 1.35759, 0.86048, 1.97714}, {0.46377, 0.47940, 0.58113, 2.54451, 5.14603},
               1e-5);
}

// Computed by the research note's own reimplementation, 4 decimals.
TEST(FeatureStats, Shrec16TrainIsCloseToTheComputedValues) {
  const std::string root = shared_dataset("shrec_16");
  if (root.empty()) GTEST_SKIP() << "shared data not found under " << GEOGRAD_SHARED_DATA;
  const FeatureStats s = compute_feature_stats(paths(models::list_classification(root, "train")), 750);
  EXPECT_EQ(s.meshes, 480);
  expect_stats(s, {1.5776, 1.3878, 1.4974, 0.8079, 1.1408}, {0.0072, 0.1182, 0.1128, 0.5418, 0.7525}, 6e-5);
}

TEST(FeatureStats, SameResultAtAnyThreadCount) {
  const std::string root = shared_dataset("coseg_aliens");
  if (root.empty()) GTEST_SKIP() << "shared data not found under " << GEOGRAD_SHARED_DATA;
  std::vector<std::string> some = paths(models::list_segmentation(root, "test"));
  const int before = num_threads();
  set_num_threads(1);
  const FeatureStats one = compute_feature_stats(some, 2280, FeatureMode::Exact);
  set_num_threads(2);
  const FeatureStats two = compute_feature_stats(some, 2280, FeatureMode::Exact);
  set_num_threads(before);
  EXPECT_EQ(one.mean, two.mean);
  EXPECT_EQ(one.std, two.std);
  // An unreadable file among them is reported by name whatever the threads.
  some.insert(some.begin() + 3, std::string(GEOGRAD_TEST_DATA) + "/mesh/nan_vertex.obj");
  expect_error<IoError>([&] { compute_feature_stats(some, 2280); }, {"nan_vertex.obj", "NaN"});
}

}  // namespace
}  // namespace geograd::mesh
