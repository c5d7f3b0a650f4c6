#pragma once
// A small SVG line chart of training curves (loss on the left axis, accuracies in
// [0, 1] on the right), written next to a checkpoint so a person can open it in a
// browser. Written atomically.
#include <map>
#include <string>
#include <vector>

namespace geograd::train {

struct Curve {
  std::string name;
  std::vector<double> values;  // one per epoch; NaN = missing
  bool is_accuracy = false;    // plotted against the [0, 1] axis
};

std::string render_svg(const std::vector<Curve>& curves, const std::string& title);
void write_svg(const std::string& path, const std::vector<Curve>& curves, const std::string& title);

}  // namespace geograd::train
