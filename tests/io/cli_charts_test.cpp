// geograd charts: a textured OBJ and a coloured PLY written together, a summary
// in text and JSON, and bad input refused with its exit code and no files.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/cli_fixture.h"

using geograd::testing::contains;
using geograd::testing::Outcome;
using geograd::testing::read_bytes;
using geograd::testing::write_bytes;
namespace fs = std::filesystem;

namespace {

const std::string kFandisk = std::string(GEOGRAD_SHARED_DATA) + "/libigl-tutorial-data/fandisk.off";

class CliCharts : public geograd::testing::CliFixture {};

}  // namespace

TEST_F(CliCharts, WritesAnAtlasAndColouredChartsWithASummary) {
  const Outcome r = run("charts '" + kFandisk + "' --out '" + dir.file("f.obj") + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_GE(j["charts"].size(), 10u);
  EXPECT_TRUE(j["failed_charts"].empty());
  EXPECT_EQ(j["ply"], dir.file("f.charts.ply"));
  int64_t faces = 0;
  for (const auto& c : j["charts"]) {
    faces += c["faces"].get<int64_t>();
    EXPECT_LE(c["angle_distortion"]["max"].get<double>(), 0.5);
  }
  EXPECT_EQ(faces, j["faces"].get<int64_t>());
  // Every corner has texture coordinates, all in [0, 1].
  std::istringstream obj(read_bytes(dir.file("f.obj")));
  int64_t vt = 0, f = 0;
  for (std::string line; std::getline(obj, line);) {
    if (line.rfind("vt ", 0) == 0) {
      double u = -1, v = -1;
      std::istringstream(line.substr(3)) >> u >> v;
      EXPECT_TRUE(u >= 0 && u <= 1 && v >= 0 && v <= 1) << line;
      ++vt;
    } else if (line.rfind("f ", 0) == 0) {
      EXPECT_EQ(std::count(line.begin(), line.end(), '/'), 3) << line;
      ++f;
    }
  }
  EXPECT_EQ(f, j["faces"].get<int64_t>());
  EXPECT_GE(vt, j["vertices"].get<int64_t>());
  EXPECT_TRUE(contains(read_bytes(dir.file("f.charts.ply")), "property uchar red"));

  const Outcome text = run("charts '" + kFandisk + "' --out '" + dir.file("t.obj") + "' --charts 4");
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_TRUE(contains(text.out, "angle max/mean")) << text.out;
  EXPECT_TRUE(contains(text.err, "wrote ")) << text.err;
}

TEST_F(CliCharts, BadInputFailsWithoutWritingAnything) {
  const std::string out = dir.file("o.obj"), ply = dir.file("o.charts.ply");
  write_bytes(out, "keep me");
  // Missing, malformed, and a mesh with no face that could be charted.
  write_bytes(dir.file("bad.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n");
  write_bytes(dir.file("flat.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n");
  for (const std::string& input : {dir.file("missing.obj"), dir.file("bad.off"), dir.file("flat.off")}) {
    const Outcome r = run("charts '" + input + "' --out '" + out + "'");
    EXPECT_EQ(r.exit_code, 1) << input << ": " << r.err;
    EXPECT_TRUE(contains(r.err, input)) << r.err;
    EXPECT_EQ(read_bytes(out), "keep me");
    EXPECT_FALSE(fs::exists(ply));
  }
  EXPECT_TRUE(contains(run("charts '" + dir.file("flat.off") + "' --out '" + out + "'").err, "no chart could be made"));
  // Bad command lines: exit 2 before anything runs.
  for (const std::string& args : {"charts '" + kFandisk + "' --out '" + dir.file("o.ply") + "'",
                                  "charts '" + kFandisk + "' --out '" + out + "' --charts 0",
                                  "charts '" + dir.file("flat.off") + "' --out '" + dir.file("flat.off") + "'"}) {
    const Outcome r = run(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
  }
  EXPECT_EQ(read_bytes(out), "keep me");
}

TEST_F(CliCharts, FacesThatCannotBeChartedAreReportedAndTheRestWritten) {
  // Two triangles and a third face on their shared edge.
  write_bytes(dir.file("nm.off"),
              "OFF\n5 3 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n3 0 1 2\n3 0 2 3\n3 0 2 4\n");
  const Outcome r = run("charts '" + dir.file("nm.off") + "' --out '" + dir.file("nm.obj") + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["failed_charts"].size(), 1u);
  EXPECT_EQ(j["failed_charts"][0]["face_ids"], nlohmann::json::array({2}));
  EXPECT_TRUE(contains(r.err, "non-manifold")) << r.err;
  EXPECT_TRUE(contains(read_bytes(dir.file("nm.obj")), "\nf 1 3 5\n"));
}
