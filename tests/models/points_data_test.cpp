// Point-model data: listings, sampling determinism and normalisation, label
// carrying from MeshCNN edge labels to points, augmentation, batching, bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "geograd/models/pointcloud/augment.h"
#include "geograd/models/pointcloud/data.h"
#include "geograd/models/pointcloud/evaluate.h"
#include "io/io_test_util.h"
#include "models/points_test_data.h"

using namespace geograd;
using namespace geograd::models::pointcloud;
using geograd::testing::expect_io_error;
using geograd::testing::ScratchDir;

namespace {
const std::string kShrec = std::string(GEOGRAD_REPO_DATA) + "/shrec_16_mini";
const std::string kHuman = std::string(GEOGRAD_REPO_DATA) + "/human_seg_mini";

CloudOptions options(int n, uint64_t seed = 0) {
  CloudOptions o;
  o.num_points = n;
  o.seed = seed;
  return o;
}

void write_text(const std::string& path, const std::string& text) { std::ofstream(path) << text; }
}  // namespace

TEST(PointData, ListsShrecMiniInMeshCnnLayout) {
  const models::Dataset train = models::list_point_split(kShrec, "train", geograd::models::Task::Classification);
  const models::Dataset test = models::list_point_split(kShrec, "test", geograd::models::Task::Classification);
  EXPECT_EQ(train.classes, (std::vector<std::string>{"alien", "glasses", "hand", "octopus", "pliers", "shark"}));
  EXPECT_EQ(train.samples.size(), 96u);
  EXPECT_EQ(test.samples.size(), 24u);
  EXPECT_EQ(test.samples.front().label, 0);
  EXPECT_EQ(test.samples.back().label, 5);
  EXPECT_TRUE(std::is_sorted(train.samples.begin(), train.samples.end(),
                             [](const auto& a, const auto& b) { return a.label < b.label; }));
}

TEST(PointData, FlatClassFoldersSplitEveryFifthFileToTest) {
  ScratchDir dir;
  for (const char* c : {"b", "a"}) {
    std::filesystem::create_directories(dir.path() / c);
    for (int i = 0; i < 7; ++i) write_text((dir.path() / c / (std::string(c) + std::to_string(i) + ".txt")).string(), "0,0,0\n");
  }
  const models::Dataset train = models::list_point_split(dir.path().string(), "train", geograd::models::Task::Classification);
  const models::Dataset test = models::list_point_split(dir.path().string(), "test", geograd::models::Task::Classification);
  EXPECT_EQ(train.classes, (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(test.samples.size(), 2u);  // position 4 of each class's 7 files
  EXPECT_EQ(test.samples[0].name, "a4");
  EXPECT_EQ(test.samples[1].name, "b4");
  EXPECT_EQ(test.samples[1].label, 1);
  EXPECT_EQ(train.samples.size(), 12u);
}

TEST(PointData, ModelNetSplitListsDefineClassesLabelsAndFiles) {
  // ModelNet's layout: shape_names in label order (not sorted), one shape per
  // line of train / test (CRLF endings too); files outside the lists are left out.
  ScratchDir dir;
  for (const char* c : {"night_stand", "bed", "sofa"}) std::filesystem::create_directories(dir.path() / c);
  for (const char* f : {"night_stand/night_stand_0001", "night_stand/night_stand_0002", "bed/bed_0003", "bed/bed_0004",
                        "bed/bed_0005"})
    write_text((dir.path() / (std::string(f) + ".txt")).string(), "0,0,0\n");
  write_text((dir.path() / "modelnet10_shape_names.txt").string(), "night_stand\r\nbed\r\nsofa\r\n");
  write_text((dir.path() / "modelnet10_train.txt").string(), "night_stand_0002\nbed_0003\nnight_stand_0001\n\n");
  write_text((dir.path() / "modelnet10_test.txt").string(), "bed_0005\n");
  const models::Dataset train = models::list_point_split(dir.path().string(), "train", geograd::models::Task::Classification);
  const models::Dataset test = models::list_point_split(dir.path().string(), "test", geograd::models::Task::Classification);
  EXPECT_EQ(train.classes, (std::vector<std::string>{"night_stand", "bed", "sofa"}));
  EXPECT_EQ(test.classes, train.classes);
  ASSERT_EQ(train.samples.size(), 3u);
  EXPECT_EQ(train.samples[0].name, "night_stand_0002");
  EXPECT_EQ(train.samples[0].label, 0);
  EXPECT_EQ(train.samples[1].label, 1);
  EXPECT_EQ(train.samples[2].path, (dir.path() / "night_stand" / "night_stand_0001.txt").string());
  ASSERT_EQ(test.samples.size(), 1u);  // bed_0004 is in neither list
  EXPECT_EQ(test.samples[0].name, "bed_0005");
  EXPECT_EQ(test.samples[0].label, 1);

  write_text((dir.path() / "modelnet10_test.txt").string(), "bed_0005\nbed_0009\n");
  expect_io_error([&] { models::list_point_split(dir.path().string(), "test", geograd::models::Task::Classification); },
                  {"modelnet10_test.txt line 2", "bed_0009.txt is missing"});
  write_text((dir.path() / "modelnet10_test.txt").string(), "chair_0001\n");
  expect_io_error([&] { models::list_point_split(dir.path().string(), "test", geograd::models::Task::Classification); },
                  {"modelnet10_test.txt line 1", "'chair_0001' is not <class>_<id>"});
  for (const char* f : {"modelnet40_shape_names.txt", "modelnet40_train.txt", "modelnet40_test.txt"})
    write_text((dir.path() / f).string(), "bed\n");
  expect_io_error([&] { models::list_point_split(dir.path().string(), "train", geograd::models::Task::Classification); },
                  {"2 sets of split lists", "modelnet10_*", "modelnet40_*"});
}

TEST(PointData, ModelNetSubsetFollowsItsListsAndNamesTheMissingTestShape) {
  const std::string root = std::string(GEOGRAD_SHARED_DATA) + "/modelnet40_normal_resampled_subset";
  if (!std::filesystem::is_directory(root)) GTEST_SKIP() << root << " is not staged";
  const models::Dataset train = models::list_point_split(root, "train", geograd::models::Task::Classification);
  EXPECT_EQ(train.classes.size(), 40u);  // "door" has no folder, yet keeps its label
  EXPECT_EQ(train.classes[13], "door");
  EXPECT_EQ(train.samples.size(), 113u);
  const PointExample ex = load_cloud(train.samples.front().path, options(1024));
  EXPECT_EQ(ex.xyz.size(), 3u * 1024);
  EXPECT_EQ(ex.normals.size(), 3u * 1024);  // the x,y,z,nx,ny,nz rows carry normals
  // The subset's cut-down test list names one shape it does not hold.
  expect_io_error([&] { models::list_point_split(root, "test", geograd::models::Task::Classification); },
                  {"modelnet40_test.txt line 1", "airplane_0627"});
}

TEST(PointData, MeshSamplingIsDeterministicPerFileAndNormalised) {
  const models::Dataset train = models::list_point_split(kShrec, "train", geograd::models::Task::Classification);
  const std::string path = train.samples[3].path;
  const PointExample a = load_cloud(path, options(512, 1)), b = load_cloud(path, options(512, 1));
  const PointExample c = load_cloud(path, options(512, 2));
  EXPECT_EQ(a.xyz, b.xyz);
  EXPECT_NE(a.xyz, c.xyz);
  EXPECT_EQ(a.normals.size(), a.xyz.size());
  double centroid[3] = {0, 0, 0}, rmax = 0;
  for (int i = 0; i < 512; ++i) {
    double r2 = 0;
    for (int d = 0; d < 3; ++d) centroid[d] += a.xyz[3 * i + d] / 512.0, r2 += a.xyz[3 * i + d] * a.xyz[3 * i + d];
    rmax = std::max(rmax, std::sqrt(r2));
  }
  for (double v : centroid) EXPECT_NEAR(v, 0, 1e-5);
  EXPECT_NEAR(rmax, 1, 1e-5);
  // The seed depends on the file name, not on where the file sits in a listing.
  EXPECT_NE(load_cloud(train.samples[4].path, options(512, 1)).xyz, a.xyz);
  EXPECT_NE(file_seed(1, "T1"), file_seed(1, "T2"));
}

TEST(PointData, SplitLoadsEveryFileOnceWithLabels) {
  const models::Dataset test = models::list_point_split(kShrec, "test", geograd::models::Task::Classification);
  const std::vector<PointExample> clouds = load_split(test, geograd::models::Task::Classification, options(64, 5));
  ASSERT_EQ(clouds.size(), 24u);
  for (size_t i = 0; i < clouds.size(); ++i) {
    EXPECT_EQ(clouds[i].label, test.samples[i].label);
    EXPECT_EQ(clouds[i].xyz, load_cloud(test.samples[i].path, options(64, 5)).xyz) << i;
  }
}

TEST(PointData, FaceLabelsAreTheMajorityOfTheEdgeLabels) {
  // Tetrahedron; MeshCNN edge order (first appearance over faces, sides v0v1, v1v2, v2v0):
  // f0 (0,1,2): e0=01 e1=12 e2=20; f1 (0,3,1): e3=03 e4=31 e0; f2 (1,3,2): e4 e5=32 e1; f3 (0,2,3): e2 e5 e3.
  const std::vector<double> v = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::vector<int32_t> f = {0, 1, 2, 0, 3, 1, 1, 3, 2, 0, 2, 3};
  const std::vector<int32_t> edge_labels = {0, 1, 1, 2, 1, 2};
  std::vector<int32_t> kept;
  const std::vector<int32_t> faces = face_labels_from_edges("tet", v, f, edge_labels, kept);
  // f0 {0,1,1} -> 1; f1 {2,1,0} all differ -> smallest 0; f2 {1,2,1} -> 1; f3 {1,2,2} -> 2.
  EXPECT_EQ(faces, (std::vector<int32_t>{1, 0, 1, 2}));
  EXPECT_EQ(kept, f);
  EXPECT_THROW(face_labels_from_edges("tet", v, f, {0, 1, 2}, kept), IoError);
}

TEST(PointData, PointsTakeTheLabelOfTheFaceTheyLieOn) {
  // Two unit squares far apart along x; all edges of the left one labelled 1, of the right one 2.
  ScratchDir dir;
  write_text(dir.file("two.obj"),
             "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 5 0 0\nv 6 0 0\nv 6 1 0\nv 5 1 0\n"
             "f 1 2 3\nf 1 3 4\nf 5 6 7\nf 5 7 8\n");
  write_text(dir.file("two.eseg"), "1\n1\n1\n1\n1\n2\n2\n2\n2\n2\n");
  const PointExample ex = load_labelled_mesh(dir.file("two.obj"), dir.file("two.eseg"), 1, 2, options(300, 3));
  ASSERT_EQ(ex.point_labels.size(), 300u);
  std::set<int32_t> seen;
  for (int i = 0; i < 300; ++i) {
    EXPECT_EQ(ex.point_labels[i], ex.xyz[3 * i] > 0 ? 1 : 0) << "point " << i << " x " << ex.xyz[3 * i];
    seen.insert(ex.point_labels[i]);
  }
  EXPECT_EQ(seen.size(), 2u);
}

TEST(PointData, HumanSegMiniCarriesLabelsOfEveryPart) {
  const models::Dataset test = models::list_point_split(kHuman, "test", geograd::models::Task::Segmentation);
  ASSERT_EQ(test.samples.size(), 4u);
  EXPECT_EQ(test.num_classes(), 8);
  const std::vector<PointExample> clouds = load_split(test, geograd::models::Task::Segmentation, options(2048, 0));
  std::set<int32_t> seen;
  for (const PointExample& ex : clouds) {
    ASSERT_EQ(ex.point_labels.size(), 2048u);
    seen.insert(ex.point_labels.begin(), ex.point_labels.end());
    // The face centroids sit in the points' frame: a point's nearest centroid is
    // nearly always one of its own part.
    ASSERT_GT(ex.face_labels.size(), 1000u);
    ASSERT_EQ(ex.face_centroids.size(), 3 * ex.face_labels.size());
    const std::vector<int32_t> nearest = nearest_labels(ex.xyz, ex.face_centroids, ex.face_labels.data());
    int64_t same = 0;
    for (size_t i = 0; i < nearest.size(); ++i) same += nearest[i] == ex.point_labels[i];
    EXPECT_GT(same, 0.95 * 2048) << ex.name;
  }
  EXPECT_EQ(seen.size(), 8u);
}

TEST(PointData, BadCloudsAreErrorsNamingTheFile) {
  ScratchDir dir;
  write_text(dir.file("empty.xyz"), "");
  write_text(dir.file("nan.xyz"), "0 0 0\nnan 1 2\n1 1 1\n");
  write_text(dir.file("same.xyz"), "1 2 3\n1 2 3\n1 2 3\n1 2 3\n");
  write_text(dir.file("three.xyz"), "0 0 0\n1 0 0\n0 1 0\n");
  expect_io_error([&] { load_cloud(dir.file("empty.xyz"), options(2)); }, {"empty.xyz"});
  expect_io_error([&] { load_cloud(dir.file("nan.xyz"), options(2)); }, {"nan.xyz"});
  expect_io_error([&] { load_cloud(dir.file("same.xyz"), options(4)); }, {"same.xyz", "coincide"});
  expect_io_error([&] { load_cloud(dir.file("three.xyz"), options(8)); }, {"three.xyz", "8"});
  expect_io_error([&] { load_cloud(dir.file("missing.xyz"), options(8)); }, {"missing.xyz"});
  write_text(dir.file("flat.obj"), "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");  // no area to sample
  expect_io_error([&] { load_cloud(dir.file("flat.obj"), options(8)); }, {"flat.obj", "area"});
  CloudOptions few = options(3);
  few.k = 20;
  try {
    load_cloud(dir.file("three.xyz"), few);
    ADD_FAILURE() << "k > points accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("k = 20"), std::string::npos) << e.what();
  }
  few = options(3);
  few.need_normals = true;
  expect_io_error([&] { load_cloud(dir.file("three.xyz"), few); }, {"three.xyz", "normals"});
}

TEST(PointAugment, EachStepDoesWhatTheRecipeSays) {
  Rng data(3);
  const std::vector<float> base = geograd::testing::toy_cloud(false, 50, data);
  auto run = [&](const PointAugment& a, uint64_t seed) {
    std::vector<float> p = base;
    Rng rng(seed);
    augment_cloud(p.data(), nullptr, nullptr, 50, a, rng);
    return p;
  };
  PointAugment rot;
  rot.rotation = Rotation::Up;
  const std::vector<float> r = run(rot, 1);
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(r[3 * i + 1], base[3 * i + 1]);  // y untouched
    EXPECT_NEAR(std::hypot(r[3 * i], r[3 * i + 2]), std::hypot(base[3 * i], base[3 * i + 2]), 1e-5);
  }
  EXPECT_NE(r, base);
  PointAugment scale;
  scale.scale_lo = 2.0 / 3, scale.scale_hi = 1.5, scale.scale_per_axis = true;
  const std::vector<float> s = run(scale, 2);
  const double sx = s[0] / base[0], sz = s[2] / base[2];
  EXPECT_GE(sx, 2.0 / 3 - 1e-6);
  EXPECT_LE(sx, 1.5 + 1e-6);
  EXPECT_GT(std::fabs(sx - sz), 1e-6);  // per axis
  for (int i = 1; i < 50; ++i) EXPECT_NEAR(s[3 * i] / base[3 * i], sx, 1e-4);
  PointAugment jitter;
  jitter.jitter_sigma = 0.01, jitter.jitter_clip = 0.05;
  const std::vector<float> j = run(jitter, 3);
  double worst = 0;
  for (size_t i = 0; i < j.size(); ++i) worst = std::max(worst, std::fabs(double(j[i]) - base[i]));
  EXPECT_GT(worst, 0);
  EXPECT_LE(worst, 0.05 + 1e-6);
  EXPECT_EQ(run(jitter, 3), j);
}

TEST(PointAugment, So3RotationsAreProperAndUniform) {
  PointAugment so3;
  so3.rotation = Rotation::So3;
  double z_mean = 0, z_sq = 0, x_mean = 0;
  const int draws = 4000;
  for (int d = 0; d < draws; ++d) {
    // The unit axes as points: they come back as the columns of the rotation.
    std::vector<float> axes = {1, 0, 0, 0, 1, 0, 0, 0, 1}, normals = axes;
    Rng rng(100 + d);
    augment_cloud(axes.data(), normals.data(), nullptr, 3, so3, rng);
    EXPECT_EQ(axes, normals);  // normals turn with the points
    const float* a = axes.data();
    auto dot = [&](int i, int j) { return a[3 * i] * a[3 * j] + a[3 * i + 1] * a[3 * j + 1] + a[3 * i + 2] * a[3 * j + 2]; };
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) ASSERT_NEAR(dot(i, j), i == j ? 1 : 0, 1e-5);
    const double det = a[0] * (a[4] * a[8] - a[5] * a[7]) - a[1] * (a[3] * a[8] - a[5] * a[6]) +
                       a[2] * (a[3] * a[7] - a[4] * a[6]);
    ASSERT_NEAR(det, 1, 1e-5);  // a rotation, not a reflection
    z_mean += a[8] / draws, z_sq += a[8] * a[8] / draws, x_mean += a[6] / draws;
  }
  // Where the z axis lands is uniform on the sphere: each coordinate has mean 0 and
  // mean square 1/3 (4000 draws: standard error ~0.01).
  EXPECT_NEAR(z_mean, 0, 0.04);
  EXPECT_NEAR(x_mean, 0, 0.04);
  EXPECT_NEAR(z_sq, 1.0 / 3, 0.03);
}

TEST(PointBatch, AugmentationIsPerExampleAndShuffleKeepsLabelsWithTheirPoints) {
  PointModelConfig c;
  c.architecture = "pointnet";
  c.task = geograd::models::Task::Segmentation;
  c.num_classes = 2;
  c.num_points = 40;
  Rng data(4);
  PointExample ex;
  ex.xyz = geograd::testing::toy_cloud(true, 40, data);
  for (int i = 0; i < 40; ++i) ex.point_labels.push_back(ex.xyz[3 * i + 1] > 0);
  PointAugment shuffle;
  shuffle.shuffle = true;
  const Batch a = make_batch({&ex, &ex}, c, &shuffle, 9, 1, {5, 6});
  const Batch b = make_batch({&ex}, c, &shuffle, 9, 1, {6});
  const Batch other_epoch = make_batch({&ex}, c, &shuffle, 9, 2, {6});
  ASSERT_EQ(a.input.xyz.shape(), (Shape{2, 40, 3}));
  const float* pa = a.input.xyz.data<float>();
  EXPECT_TRUE(std::equal(pa + 120, pa + 240, b.input.xyz.data<float>()));  // example 6 alike in both batches
  EXPECT_FALSE(std::equal(pa, pa + 120, pa + 120));
  EXPECT_FALSE(std::equal(pa + 120, pa + 240, other_epoch.input.xyz.data<float>()));
  for (int r = 0; r < 80; ++r) EXPECT_EQ(a.targets.data<int32_t>()[r], pa[3 * r + 1] > 0 ? 1 : 0) << r;
  const Batch clean = make_batch({&ex}, c);
  EXPECT_TRUE(std::equal(ex.xyz.begin(), ex.xyz.end(), clean.input.xyz.data<float>()));
}

namespace {
// n points on a helix about `centre`, `size` across, as "x y z" lines with all
// the digits float32 keeps.
std::string helix(int n, double centre, double size) {
  std::string text;
  char line[128];
  for (int i = 0; i < n; ++i) {
    const double t = 6.283185307179586 * i / n;
    std::snprintf(line, sizeof line, "%.9g %.9g %.9g\n", centre + size / 2 * std::cos(3 * t),
                  centre + size / 2 * std::sin(3 * t), centre + size / 2 * (t / 3.14159 - 1));
    text += line;
  }
  return text;
}

bool any_contains(const std::vector<std::string>& warnings, const std::string& part) {
  for (const std::string& w : warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}
}  // namespace

// What unit-sphere normalisation cannot make into a cloud like the ones a model
// trains on is loaded (the model still answers) with a warning naming the file.
TEST(PointData, CloudsNormalisationCannotRescueAreLoadedWithAWarning) {
  ScratchDir dir;
  write_text(dir.file("usual.xyz"), helix(64, 0.3, 2));
  write_text(dir.file("far.xyz"), helix(64, 1e5, 1));        // float32 steps of 0.0078 at 1e5: a grid of 0.016
  write_text(dir.file("near.xyz"), helix(64, 1e3, 1));       // steps of 6e-5: a grid of 1.2e-4, fine
  write_text(dir.file("huge.xyz"), helix(64, 0, 1e12));
  write_text(dir.file("tiny.xyz"), helix(64, 0, 1e-12));
  std::string outliers = helix(62, 0, 1e-3);
  outliers += "5 0 0\n0 5 0\n";
  write_text(dir.file("outliers.xyz"), outliers);
  const auto warnings = [&](const std::string& name) { return load_cloud(dir.file(name), options(64)).warnings; };
  EXPECT_EQ(warnings("usual.xyz"), std::vector<std::string>{});
  EXPECT_EQ(warnings("near.xyz"), std::vector<std::string>{});
  const std::vector<std::string> far = warnings("far.xyz");
  ASSERT_EQ(far.size(), 1u);
  EXPECT_NE(far[0].find(dir.file("far.xyz") + ": its points lie within"), std::string::npos) << far[0];
  EXPECT_NE(far[0].find("nearly coincident"), std::string::npos) << far[0];
  EXPECT_NE(far[0].find("its answer may mean little"), std::string::npos) << far[0];
  for (const char* name : {"huge.xyz", "tiny.xyz"}) {
    const std::vector<std::string> w = warnings(name);
    ASSERT_EQ(w.size(), 1u) << name;
    EXPECT_NE(w[0].find(std::string(name) + ": coordinates up to "), std::string::npos) << w[0];
    EXPECT_NE(w[0].find("outside 1e-10 .. 1e+10"), std::string::npos) << w[0];
  }
  const std::vector<std::string> out = warnings("outliers.xyz");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NE(out[0].find("half of its points lie within"), std::string::npos) << out[0];
  // Only the points the model takes count: the first 62 alone are a helix.
  EXPECT_EQ(load_cloud(dir.file("outliers.xyz"), options(62)).warnings, std::vector<std::string>{});

  // A mesh is judged by the points sampled on it, after what reading it repaired.
  write_text(dir.file("far.obj"), "v 100000 100000 100000\nv 100000.5 100000 100000\nv 100000 100000.5 100000\n"
                                  "v 100000 100000 100000.5\nf 1 2 3 4\n");
  const std::vector<std::string> mesh = warnings("far.obj");
  ASSERT_EQ(mesh.size(), 2u);
  EXPECT_NE(mesh[0].find("split into triangles"), std::string::npos) << mesh[0];
  EXPECT_TRUE(any_contains(mesh, "nearly coincident")) << mesh[1];
  EXPECT_EQ(load_cloud(kShrec + "/alien/test/T124.obj", options(256)).warnings, std::vector<std::string>{});
}
