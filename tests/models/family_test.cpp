// The model-family seam: the registry finds families by preset and checkpoint,
// and the family options of a request are checked against the family's specs.
#include <cmath>
#include <functional>
#include <set>

#include "geograd/core/error.h"
#include "geograd/models/family.h"

using namespace geograd;
using namespace geograd::models;

namespace {

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST(ModelFamilies, EveryPresetBelongsToExactlyOneFamily) {
  ASSERT_EQ(families().size(), 4u);
  std::set<std::string> names, family_names;
  for (const Family* f : families()) {
    EXPECT_TRUE(family_names.insert(f->name).second) << f->name;
    EXPECT_FALSE(f->presets.empty()) << f->name;
    EXPECT_FALSE(f->architectures.empty()) << f->name;
    for (const PresetInfo& p : f->presets) {
      EXPECT_TRUE(names.insert(p.name).second) << p.name << " is a preset of two families";
      EXPECT_EQ(&family_of_preset(p.name), f) << p.name;
      EXPECT_FALSE(p.summary.empty()) << p.name;
    }
  }
  EXPECT_EQ(family_of_preset("shrec_16").name, "meshcnn");
  EXPECT_EQ(family_of_preset("dgcnn-cls").name, "pointcloud");
  EXPECT_EQ(family_of_preset("gcn-seg").name, "meshgraph");
  const std::string e = message_of([] { family_of_preset("meshnet"); });
  EXPECT_TRUE(contains(e, "unknown preset 'meshnet'") && contains(e, "shrec_16") && contains(e, "pointnet2-seg")) << e;
}

TEST(ModelFamilies, OptionNamesAreUniqueWithinAFamily) {
  for (const Family* f : families()) {
    std::set<std::string> names;
    for (const OptionSpec& s : f->train_options) EXPECT_TRUE(names.insert(s.name).second) << f->name << " " << s.name;
  }
}

TEST(ModelFamilies, LoadModelPicksTheFamilyFromTheCheckpoint) {
  const std::string models = std::string(GEOGRAD_REPO_DATA) + "/models/";
  const auto shrec = load_model(models + "shrec_16.safetensors");
  EXPECT_EQ(shrec->task(), Task::Classification);
  EXPECT_EQ(shrec->class_names().size(), 30u);
  const auto human = load_model(models + "human_seg.safetensors");
  EXPECT_EQ(human->task(), Task::Segmentation);
  EXPECT_EQ(human->class_names().size(), 8u);
  // A task the model does not have says which command to use.
  EXPECT_TRUE(contains(message_of([&] { human->classify({std::string(GEOGRAD_REPO_DATA) + "/shrec_16_mini"}); }), "geograd segment"));
  // Not a checkpoint any family reads: the file and its architecture are named.
  const std::string tensors = std::string(GEOGRAD_TEST_DATA) + "/io/fixture.safetensors";
  EXPECT_THROW(load_model(tensors), IoError);
  EXPECT_TRUE(contains(message_of([&] { load_model(tensors); }), "fixture.safetensors: architecture"));
}

TEST(TrainRequestOptions, CheckedAgainstTheFamilySpecs) {
  const std::vector<OptionSpec> specs = {OptionSpec::integer("points", "", 1), OptionSpec::real("frac", "", 0, 1),
                                         OptionSpec::text("mode", "", {"a", "b"}), OptionSpec::flag("on", ""),
                                         OptionSpec::integers("widths", "", 1)};
  TrainRequest r;
  r.preset = "toy";
  check_options(r, specs, "toy-model");  // nothing given
  r.options = {{"points", int64_t{3}}, {"frac", 0.5}, {"mode", std::string("b")}, {"on", true},
               {"widths", std::vector<int64_t>{4, 8}}};
  check_options(r, specs, "toy-model");
  EXPECT_EQ(r.integer("points"), 3);
  EXPECT_EQ(r.real("frac"), 0.5);
  EXPECT_EQ(r.real("points"), 3.0);  // an integer is a number too
  EXPECT_EQ(r.text("mode"), "b");
  EXPECT_TRUE(r.flag("on"));
  EXPECT_FALSE(r.flag("off"));
  EXPECT_EQ(r.integers("widths"), (std::vector<int64_t>{4, 8}));
  EXPECT_FALSE(r.integer("absent").has_value());

  auto refused = [&](const std::string& name, OptionValue v) {
    TrainRequest bad = r;
    bad.options[name] = std::move(v);
    return message_of([&] { check_options(bad, specs, "toy-model"); });
  };
  EXPECT_EQ(refused("k", int64_t{8}), "--k does not apply to toy-model presets such as 'toy'");
  EXPECT_TRUE(contains(refused("points", int64_t{0}), "--points must lie in [1, inf]"));
  EXPECT_TRUE(contains(refused("points", 2.5), "--points takes an integer"));
  EXPECT_TRUE(contains(refused("frac", std::nan("")), "--frac must lie in [0, 1]"));
  EXPECT_TRUE(contains(refused("mode", std::string("c")), "'c' is not one of its choices"));
  EXPECT_TRUE(contains(refused("widths", std::vector<int64_t>{}), "takes 1 to 16 values"));
  EXPECT_TRUE(contains(refused("widths", std::vector<int64_t>{4, 0}), "--widths must lie in [1, inf]"));
  EXPECT_TRUE(contains(refused("on", std::string("yes")), "--on takes no value"));
}
