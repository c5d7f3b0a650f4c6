#include "geograd/train/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "geograd/io/atomic_file.h"

namespace geograd::train {

namespace {
constexpr double kW = 720, kH = 400, kLeft = 60, kRight = 60, kTop = 40, kBottom = 40;
const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"};

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}
}  // namespace

std::string render_svg(const std::vector<Curve>& curves, const std::string& title) {
  size_t n = 0;
  double loss_max = 0;
  for (const Curve& c : curves) {
    n = std::max(n, c.values.size());
    if (!c.is_accuracy)
      for (double v : c.values)
        if (std::isfinite(v)) loss_max = std::max(loss_max, v);
  }
  if (loss_max <= 0) loss_max = 1;
  const double pw = kW - kLeft - kRight, ph = kH - kTop - kBottom;
  auto x_of = [&](size_t i) { return kLeft + (n > 1 ? pw * i / (n - 1) : pw / 2); };
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kW << "\" height=\"" << kH
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << kW / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" << title << "</text>\n"
    << "<rect x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"#888\"/>\n";
  for (int t = 0; t <= 4; ++t) {  // axis labels: loss left, accuracy right
    const double y = kTop + ph * (1 - t / 4.0);
    s << "<text x=\"" << kLeft - 6 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">" << fmt(loss_max * t / 4)
      << "</text>\n<text x=\"" << kW - kRight + 6 << "\" y=\"" << y + 4 << "\">" << fmt(t / 4.0) << "</text>\n"
      << "<line x1=\"" << kLeft << "\" x2=\"" << kW - kRight << "\" y1=\"" << y << "\" y2=\"" << y
      << "\" stroke=\"#eee\"/>\n";
  }
  s << "<text x=\"" << kW / 2 << "\" y=\"" << kH - 10 << "\" text-anchor=\"middle\">epoch (1-" << n << ")</text>\n";
  for (size_t c = 0; c < curves.size(); ++c) {
    const Curve& cv = curves[c];
    const char* color = kColors[c % 6];
    s << "<polyline fill=\"none\" stroke=\"" << color << "\" stroke-width=\"1.8\" points=\"";
    for (size_t i = 0; i < cv.values.size(); ++i) {
      if (!std::isfinite(cv.values[i])) continue;
      const double frac = cv.is_accuracy ? cv.values[i] : cv.values[i] / loss_max;
      s << fmt(x_of(i)) << "," << fmt(kTop + ph * (1 - std::clamp(frac, 0.0, 1.0))) << " ";
    }
    s << "\"/>\n<text x=\"" << kLeft + 10 + 150 * c << "\" y=\"" << kTop + 16 << "\" fill=\"" << color << "\">"
      << cv.name << (cv.is_accuracy ? " (right)" : " (left)") << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

void write_svg(const std::string& path, const std::vector<Curve>& curves, const std::string& title) {
  io::write_file_atomically(path, render_svg(curves, title));
}

}  // namespace geograd::train
