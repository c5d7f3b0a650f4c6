#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "geograd/core/error.h"
#include "geograd/train/progress.h"
#include "geograd/train/svg_plot.h"

using namespace geograd::train;

TEST(SvgPlot, HasOnePolylinePerCurveAndSkipsMissingPoints) {
  const std::string svg = render_svg({{"loss", {2.0, 1.0, NAN, 0.5}, false}, {"test_acc", {0.2, 0.5, 0.7, 0.9}, true}},
                                     "run");
  size_t count = 0;
  for (size_t at = svg.find("<polyline"); at != std::string::npos; at = svg.find("<polyline", at + 1)) ++count;
  EXPECT_EQ(count, 2u);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_NE(svg.find("test_acc"), std::string::npos);
  EXPECT_EQ(svg.rfind("</svg>"), svg.size() - 7);
}

TEST(SvgPlot, WritesAtomicallyAndReportsBadPaths) {
  const std::string path = std::string(GEOGRAD_BINARY_DIR) + "/plot_test.svg";
  write_svg(path, {{"loss", {1, 2}, false}}, "t");
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_NE(s.str().find("<svg"), std::string::npos);
  std::remove(path.c_str());
  EXPECT_THROW(write_svg("/nonexistent-dir/x.svg", {}, "t"), geograd::IoError);
}

TEST(Progress, FormatsDurations) {
  EXPECT_EQ(format_duration(12.2), "12s");
  EXPECT_EQ(format_duration(185), "3m05s");
  EXPECT_EQ(format_duration(3720), "1h02m");
}
