// Fitting a learned implicit surface to one cloud and meshing it (see
// recon/neural_surface.h).
#include "geograd/recon/neural_surface.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "geograd/autograd/grad_mode.h"
#include "geograd/core/error.h"
#include "geograd/core/random.h"
#include "geograd/ops/loss.h"
#include "geograd/optim/adam.h"
#include "geograd/recon/field_decoders.h"
#include "geograd/recon/field_samples.h"
#include "geograd/recon/marching_cubes.h"

namespace geograd::recon {
namespace {

using Clock = std::chrono::steady_clock;

constexpr int64_t kMinPoints = 10;
constexpr double kClamp = 0.1;          // DeepSDF's ClampingDistance
constexpr double kUnitRadius = 1 / 1.03;  // DeepSDF's normalisation into the unit sphere
constexpr int64_t kGridChunk = 1 << 15;   // points per forward pass when evaluating the grid

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// normalised = (p - centre) * scale.
struct Frame {
  std::array<double, 3> centre{0, 0, 0};
  double scale = 1;
};

Frame unit_sphere_frame(const std::vector<double>& xyz, const std::string& source) {
  std::array<double, 3> lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (size_t i = 0; i < xyz.size(); ++i) lo[i % 3] = std::min(lo[i % 3], xyz[i]), hi[i % 3] = std::max(hi[i % 3], xyz[i]);
  Frame f;
  for (int k = 0; k < 3; ++k) f.centre[k] = (lo[k] + hi[k]) / 2;
  double radius = 0;
  for (size_t i = 0; i < xyz.size(); i += 3) {
    double r2 = 0;
    for (int k = 0; k < 3; ++k) r2 += (xyz[i + k] - f.centre[k]) * (xyz[i + k] - f.centre[k]);
    radius = std::max(radius, std::sqrt(r2));
  }
  GEOGRAD_CHECK(radius > 0 && std::isfinite(radius), source, ": all points are at one position; no surface to fit");
  f.scale = kUnitRadius / radius;
  return f;
}

std::shared_ptr<nn::Layer> make_decoder(NeuralField field, int64_t width) {
  if (field == NeuralField::SignedDistance) {
    SdfDecoderConfig c;
    if (width > 0) c.width = width;
    return std::make_shared<SdfDecoder>(c);
  }
  OccupancyDecoderConfig c;
  if (width > 0) c.width = width;
  return std::make_shared<OccupancyDecoder>(c);
}

// Targets: the clamped distance for SDF, the inside label (distance < 0) for occupancy.
Tensor field_loss(NeuralField field, const Tensor& prediction, const Tensor& target) {
  return field == NeuralField::SignedDistance ? clamped_l1_loss(prediction, target, kClamp)
                                              : bce_with_logits(prediction, target);
}

// The field on resolution^3 points over [-1, 1]^3, positive outside (the
// occupancy's logit negated), border points at least `outside`.
ScalarGrid evaluate_grid(NeuralField field, nn::Layer& decoder, int resolution) {
  ScalarGrid g;
  const int64_t n = resolution;
  const double h = 2.0 / double(n - 1);
  g.size = {n, n, n};
  g.origin = {-1, -1, -1};
  g.spacing = {h, h, h};
  g.values.resize(n * n * n);
  NoGradGuard no_grad;
  decoder.eval();
  std::vector<float> points;
  for (int64_t begin = 0; begin < n * n * n; begin += kGridChunk) {
    const int64_t end = std::min(n * n * n, begin + kGridChunk);
    points.resize(3 * (end - begin));
    for (int64_t i = begin; i < end; ++i) {
      const int64_t idx[3] = {i % n, i / n % n, i / (n * n)};
      for (int k = 0; k < 3; ++k) points[3 * (i - begin) + k] = static_cast<float>(-1 + h * idx[k]);
    }
    const Tensor out = decoder.forward(Tensor::from_vector(points, Shape{end - begin, 3}));
    const float* v = out.data<float>();
    for (int64_t i = begin; i < end; ++i) g.values[i] = field == NeuralField::Occupancy ? -v[i - begin] : v[i - begin];
  }
  const float outside = static_cast<float>(h);
  for (int64_t z = 0; z < n; ++z)
    for (int64_t y = 0; y < n; ++y)
      for (int64_t x = 0; x < n; ++x)
        if (x == 0 || y == 0 || z == 0 || x == n - 1 || y == n - 1 || z == n - 1) {
          float& v = g.values[x + n * (y + n * z)];
          v = std::max(v, outside);
        }
  return g;
}

}  // namespace

const std::string& neural_field_name(NeuralField field) {
  static const std::string sdf = "sdf", occupancy = "occupancy";
  return field == NeuralField::SignedDistance ? sdf : occupancy;
}

NeuralSurfaceResult fit_neural_surface(NeuralField field, const std::vector<double>& xyz,
                                       const std::vector<double>& normals, const NeuralSurfaceOptions& o,
                                       const std::string& source) {
  const std::string& name = neural_field_name(field);
  GEOGRAD_CHECK(o.steps >= 1 && o.batch >= 1 && o.width >= 0 && o.resolution >= 8 && o.resolution <= 2048 &&
                    o.samples >= 1 && o.lr > 0 && std::isfinite(o.lr),
                source, ": ", name, ": steps ", o.steps, ", batch ", o.batch, ", width ", o.width, ", resolution ",
                o.resolution, ", samples ", o.samples, ", lr ", o.lr,
                " (need positive steps, batch, samples and lr, resolution 8 to 2048)");
  GEOGRAD_CHECK(xyz.size() % 3 == 0 && normals.size() == xyz.size(), source, ": ", name, ": ", xyz.size(),
                " coordinates and ", normals.size(), " normal components");
  const int64_t n = static_cast<int64_t>(xyz.size() / 3);
  GEOGRAD_CHECK(n >= kMinPoints, source, ": ", n, " points; a surface needs at least ", kMinPoints);
  NeuralSurfaceResult r;
  const Frame frame = unit_sphere_frame(xyz, source);
  std::vector<double> unit(xyz.size());
  for (size_t i = 0; i < xyz.size(); ++i) unit[i] = (xyz[i] - frame.centre[i % 3]) * frame.scale;

  auto start = Clock::now();
  const FieldSamples samples = sample_signed_distances(unit, normals, {o.samples, 47.0 / 50.0, 0.005, o.seed});
  std::vector<float> target(samples.distance);
  if (field == NeuralField::Occupancy)
    for (float& t : target) t = t < 0 ? 1.0f : 0.0f;
  r.samples = samples.size();
  r.stages.push_back({"samples", seconds_since(start)});

  start = Clock::now();
  manual_seed(o.seed);
  const std::shared_ptr<nn::Layer> decoder = make_decoder(field, o.width);
  r.parameters = decoder->num_parameters();
  optim::Adam adam(decoder->parameters(), optim::AdamOptions{o.lr});
  Rng pick(o.seed ^ 0x5DF5EEDull);
  const int report = std::max(1, o.steps / 20), tail = std::max(1, o.steps / 20);
  std::vector<float> batch_points(3 * o.batch), batch_target(o.batch);
  double interval_loss = 0, tail_loss = 0;
  decoder->train();
  for (int step = 1; step <= o.steps; ++step) {
    adam.set_lr(o.lr * std::pow(0.5, std::floor(4.0 * (step - 1) / o.steps)));
    for (int64_t b = 0; b < o.batch; ++b) {
      const int64_t i = static_cast<int64_t>(pick.below(static_cast<uint64_t>(r.samples)));
      for (int k = 0; k < 3; ++k) batch_points[3 * b + k] = samples.points[3 * i + k];
      batch_target[b] = target[i];
    }
    const Tensor loss = field_loss(field, decoder->forward(Tensor::from_vector(batch_points, Shape{o.batch, 3})),
                                   Tensor::from_vector(batch_target, Shape{o.batch, 1}));
    adam.zero_grad();
    loss.backward();
    adam.step();
    const double value = loss.item();
    GEOGRAD_CHECK(std::isfinite(value), source, ": ", name, ": the loss became ", value, " at step ", step);
    interval_loss += value;
    if (step > o.steps - tail) tail_loss += value;
    if (o.progress && (step % report == 0 || step == o.steps)) {
      const double elapsed = seconds_since(start);
      char line[160];
      std::snprintf(line, sizeof line, "%s step %d/%d: loss %.5f; %.1f s, ETA %.0f s", name.c_str(), step, o.steps,
                    interval_loss / (step % report == 0 ? report : step % report), elapsed,
                    elapsed / step * (o.steps - step));
      o.progress(line);
    }
    if (step % report == 0) interval_loss = 0;
  }
  r.loss = tail_loss / tail;
  r.stages.push_back({"fit", seconds_since(start)});

  start = Clock::now();
  const ScalarGrid grid = evaluate_grid(field, *decoder, o.resolution);
  r.stages.push_back({"field", seconds_since(start)});
  if (o.progress) {
    char line[120];
    std::snprintf(line, sizeof line, "%s field on %d^3 points: %.1f s", name.c_str(), o.resolution, r.stages.back().seconds);
    o.progress(line);
  }

  r.voxel = grid.spacing[0] / frame.scale;
  start = Clock::now();
  IsoSurface mesh = marching_cubes(grid, 0);
  r.stages.push_back({"marching_cubes", seconds_since(start)});
  GEOGRAD_CHECK(mesh.num_faces() > 0, source, ": ", name, ": the fitted field has no surface in the grid (loss ",
                r.loss, "; try more --steps)");
  for (size_t i = 0; i < mesh.vertices.size(); ++i)
    mesh.vertices[i] = frame.centre[i % 3] + mesh.vertices[i] / frame.scale;
  r.vertices = std::move(mesh.vertices);
  r.faces = std::move(mesh.faces);
  return r;
}

}  // namespace geograd::recon
