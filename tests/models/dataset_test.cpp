// MeshCNN dataset listings, and the edge order their label files depend on:
// every .eseg of the shared segmentation sets has one label per edge of ours, and
// the labels are spatially coherent in our order (a wrong order scrambles them).
#include <algorithm>
#include <filesystem>
#include <fstream>

#include "geograd/core/parallel.h"
#include "geograd/io/labels.h"
#include "geograd/mesh/meshcnn_prepare.h"
#include "geograd/models/dataset.h"
#include "mesh/mesh_fixtures.h"

namespace geograd::models {
namespace {

using io::read_eseg;
using io::read_seseg;
using mesh::PreparedMesh;
using geograd::testing::expect_error;
using geograd::testing::shared_dataset;

const char* const kSegSets[] = {"human_seg", "coseg_aliens", "coseg_chairs", "coseg_vases"};

std::string cache_dir() { return std::string(GEOGRAD_BINARY_DIR) + "/test_cache/meshcnn"; }

TEST(Dataset, ClassificationLayoutSortedByName) {
  const std::string root = shared_dataset("shrec_16");
  if (root.empty()) GTEST_SKIP() << "shared data not found under " << GEOGRAD_SHARED_DATA;
  const Dataset train = list_classification(root, "train"), test = list_classification(root, "test");
  ASSERT_EQ(train.num_classes(), 30);
  EXPECT_EQ(train.classes.front(), "alien");
  EXPECT_TRUE(std::is_sorted(train.classes.begin(), train.classes.end()));
  EXPECT_EQ(train.samples.size(), 480u);
  EXPECT_EQ(test.samples.size(), 120u);
  std::vector<int> per_class(30, 0);
  for (size_t i = 0; i < train.samples.size(); ++i) {
    const Sample& s = train.samples[i];
    ASSERT_GE(s.label, 0);
    ++per_class[s.label];
    EXPECT_NE(s.path.find("/" + train.classes[s.label] + "/train/"), std::string::npos) << s.path;
    if (i > 0 && train.samples[i - 1].label == s.label) {
      EXPECT_LT(train.samples[i - 1].name, s.name);
    }
  }
  for (int n : per_class) EXPECT_EQ(n, 16);
}

TEST(Dataset, ClassificationWithFewClassesAndErrors) {
  const std::string cubes = shared_dataset("cubes");
  if (cubes.empty()) GTEST_SKIP() << "shared data not found under " << GEOGRAD_SHARED_DATA;
  const Dataset d = list_classification(cubes, "test");
  EXPECT_EQ(d.classes, (std::vector<std::string>{"lmfish", "tree"}));
  EXPECT_EQ(d.samples.size(), 60u);
  EXPECT_EQ(d.samples.front().label, 0);
  EXPECT_EQ(d.samples.back().label, 1);
  expect_error<IoError>([] { list_classification(std::string(GEOGRAD_TEST_DATA) + "/nowhere", "train"); },
                        {"nowhere", "is not a directory"});
}

TEST(Dataset, SegmentationClassesFromClassesTxtOrFromTheLabels) {
  const std::string human = shared_dataset("human_seg"), chairs = shared_dataset("coseg_chairs");
  if (human.empty() || chairs.empty()) GTEST_SKIP() << "shared data not found under " << GEOGRAD_SHARED_DATA;
  const Dataset h = list_segmentation(human, "train");
  EXPECT_EQ(h.samples.size(), 381u);
  EXPECT_EQ(h.num_classes(), 8);
  EXPECT_EQ(h.label_offset, 1);
  EXPECT_TRUE(std::is_sorted(h.samples.begin(), h.samples.end(),
                             [](const Sample& a, const Sample& b) { return a.name < b.name; }));
  // coseg_chairs has no classes.txt: labels 1..3 are collected from the files.
  const Dataset c = list_segmentation(chairs, "test");
  EXPECT_EQ(c.num_classes(), 3);
  EXPECT_EQ(c.label_offset, 1);
  EXPECT_EQ(c.samples.size(), 60u);
}

TEST(Dataset, EveryEsegHasOneLabelPerEdgeInOurOrder) {
  int64_t files = 0;
  for (const char* set : kSegSets) {
    const std::string root = shared_dataset(set);
    if (root.empty()) GTEST_SKIP() << "shared data not found under " << GEOGRAD_SHARED_DATA;
    for (const char* split : {"train", "test"}) {
      const Dataset d = list_segmentation(root, split);
      std::vector<int64_t> agree(d.samples.size()), pairs(d.samples.size());
      std::vector<std::string> bad(d.samples.size());
      parallel_for(static_cast<int64_t>(d.samples.size()), 1, [&](int64_t b, int64_t e) {
        for (int64_t i = b; i < e; ++i) {
          const Sample& s = d.samples[i];
          PreparedMesh p;
          std::vector<int32_t> labels;
          try {  // nothing may escape the parallel region
            p = mesh::prepare_mesh(s.path);
            labels = read_eseg(s.seg_path, d.label_offset, d.num_classes());
          } catch (const std::exception& ex) {
            bad[i] = ex.what();
            continue;
          }
          if (static_cast<int64_t>(labels.size()) != p.num_edges()) {
            bad[i] = s.name + ": " + std::to_string(labels.size()) + " labels, " + std::to_string(p.num_edges()) +
                     " edges";
            continue;
          }
          for (int64_t edge = 0; edge < p.num_edges(); ++edge) {
            for (int k = 0; k < 4; ++k) {
              const int32_t nb = p.mesh.gemm[4 * edge + k];
              if (nb < 0) continue;
              ++pairs[i];
              agree[i] += labels[edge] == labels[nb];
            }
          }
        }
      });
      int64_t a = 0, n = 0;
      for (size_t i = 0; i < d.samples.size(); ++i) {
        EXPECT_TRUE(bad[i].empty()) << set << "/" << split << " " << bad[i];
        a += agree[i];
        n += pairs[i];
      }
      // Parts are large patches: neighbours share a label almost always. A
      // scrambled order would agree about as often as two random labels (< 0.5).
      EXPECT_GT(static_cast<double>(a) / static_cast<double>(n), 0.9) << set << "/" << split;
      files += static_cast<int64_t>(d.samples.size());
    }
  }
  EXPECT_EQ(files, 381 + 18 + 169 + 29 + 337 + 60 + 252 + 45);
}

TEST(Dataset, SoftLabelsUnpackAndAgreeWithTheHardLabels) {
  for (const char* set : {"coseg_aliens", "coseg_chairs"}) {
    const std::string root = shared_dataset(set);
    if (root.empty()) GTEST_SKIP() << "shared data not found under " << GEOGRAD_SHARED_DATA;
    const std::string sseg = unpack_sseg(root, cache_dir());
    EXPECT_EQ(unpack_sseg(root, cache_dir()), sseg);  // the second call reuses the cache
    const Dataset d = list_segmentation(root, "test", sseg);
    int64_t supported = 0, edges = 0;  // edges whose hard label has a non-zero soft weight
    for (const Sample& s : d.samples) {
      const std::vector<int32_t> hard = read_eseg(s.seg_path, d.label_offset, d.num_classes());
      int64_t columns = 0;
      const std::vector<float> soft = read_seseg(s.sseg_path, columns);
      ASSERT_GE(columns, d.num_classes()) << s.sseg_path;  // chairs: 3 classes, 4 columns
      ASSERT_EQ(static_cast<int64_t>(soft.size()), columns * static_cast<int64_t>(hard.size())) << s.sseg_path;
      for (size_t e = 0; e < hard.size(); ++e) supported += soft[columns * e + hard[e]] > 0.0f;
      edges += static_cast<int64_t>(hard.size());
    }
    // The files themselves disagree on a few edges (aliens: 107 of 445,534 over
    // both splits), so ask for 99.9%; misaligned rows would agree far less often.
    EXPECT_GT(static_cast<double>(supported) / static_cast<double>(edges), 0.999) << set;
  }
}

// Files sort by their path as a string, folders by name; only known
// extensions are listed.
TEST(Dataset, ClassificationListingOrderOnMadeUpFolders) {
  const std::filesystem::path dir = std::string(GEOGRAD_BINARY_DIR) + "/test_tmp/dataset_order";
  std::filesystem::remove_all(dir);
  const std::string tet = std::string(GEOGRAD_TEST_DATA) + "/mesh/tetrahedron.obj";
  for (const char* f : {"b/train/x.obj", "b/train/W.OFF", "b/train/a_1.obj", "b/train/a-1.obj", "b/train/a.obj",
                        "a/train/z.obj", "a/train/notes.txt", "a/test/q.obj"}) {
    std::filesystem::create_directories((dir / f).parent_path());
    std::filesystem::copy_file(tet, dir / f);
  }
  std::filesystem::create_directories(dir / "c");  // a class without this split
  const Dataset d = list_classification(dir.string(), "train");
  EXPECT_EQ(d.classes, (std::vector<std::string>{"a", "b", "c"}));
  std::vector<std::string> names;
  std::vector<int32_t> labels;
  for (const Sample& s : d.samples) names.push_back(s.name), labels.push_back(s.label);
  EXPECT_EQ(names, (std::vector<std::string>{"z", "W", "a-1", "a", "a_1", "x"}));
  EXPECT_EQ(labels, (std::vector<int32_t>{0, 1, 1, 1, 1, 1}));
  EXPECT_EQ(d.samples[0].path, (dir / "a/train/z.obj").string());
}

TEST(Dataset, CollectFilesWalksFoldersSortedAndKeepsFilesAsGiven) {
  const std::filesystem::path dir = std::string(GEOGRAD_BINARY_DIR) + "/test_tmp/dataset_collect";
  std::filesystem::remove_all(dir);
  for (const char* f : {"in/b.obj", "in/a/z.obj", "in/a-b.obj", "in/a/c.txt", "one.txt"}) {
    std::filesystem::create_directories((dir / f).parent_path());
    std::ofstream(dir / f) << "x";
  }
  const auto is_obj = [](const std::string& p) { return p.size() > 4 && p.substr(p.size() - 4) == ".obj"; };
  const std::string in = (dir / "in").string(), one = (dir / "one.txt").string();
  // By the whole path as a string: "a-b.obj" before "a/z.obj" ('-' < '/').
  EXPECT_EQ(collect_files({one, in}, is_obj, "objs"),
            (std::vector<std::string>{one, in + "/a-b.obj", in + "/a/z.obj", in + "/b.obj"}));
  expect_error<IoError>([&] { collect_files({(dir / "nope").string()}, is_obj, "objs"); },
                        {"nope", "no such file or directory"});
  const auto none = [](const std::string&) { return false; };
  expect_error<IoError>([&] { collect_files({(dir / "in/a").string()}, none, "objs"); },
                        {"in/a", "no objs in this directory"});
}

TEST(Dataset, SegmentationErrors) {
  const std::string dir = std::string(GEOGRAD_BINARY_DIR) + "/test_tmp/dataset";
  std::filesystem::create_directories(dir + "/train");
  std::filesystem::create_directories(dir + "/seg");
  // A mesh without its label file.
  std::filesystem::copy_file(std::string(GEOGRAD_TEST_DATA) + "/mesh/tetrahedron.obj", dir + "/train/tet.obj",
                             std::filesystem::copy_options::overwrite_existing);
  expect_error<IoError>([&] { list_segmentation(dir, "train"); }, {"tet.obj", "has no label file", "tet.eseg"});
  expect_error<IoError>([&] { list_segmentation(dir, "test"); }, {"is not a directory"});
  expect_error<IoError>([&] { unpack_sseg(dir, cache_dir()); }, {"neither sseg/ nor sseg.tar.xz"});
}

}  // namespace
}  // namespace geograd::models
