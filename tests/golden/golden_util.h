#pragma once
// What every golden test against PyTorch needs: the committed files, tensors by
// name prefix, and a max-norm comparison: max |got - want| within a bound that
// scales with max |want|, in float64, so an entry near zero is not held to a
// relative bound it cannot meet in float32. Generators: tests/golden/make_*goldens.py.
//
// The float32 bound of each tensor comes from its float64 twin (check_step):
//   bound = kSafety * (eps32 / eps64 * err64 + moved + eps32 * max |want|)
// Two estimates of eps32 times the tensor's condition in the step as computed:
// err64, the float64 step's max error against the file, is eps64 times how much
// the step amplifies its own rounding (cancellation in a sum, a norm's
// backward); moved, the error of the float64 step from the file's inputs and
// weights each scaled by (1 + eps32 * u), u uniform in [-1, 1], is how far
// float32-sized input error carries (a long sum, where err64 may be luckily 0).
// So the bound holds whatever order a build or CPU sums in. Float64 keeps a
// fixed rtol.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <utility>

#include "geograd/io/safetensors.h"
#include "geograd/nn/module.h"

namespace geograd::golden {

inline const std::string kGoldenDir = std::string(GEOGRAD_TEST_DATA) + "/../golden/data/";

inline io::TensorFile read_golden(const std::string& file_name) { return io::read_safetensors(kGoldenDir + file_name); }

// The tensors whose names start with `prefix`, under the rest of their names.
inline std::map<std::string, Tensor> with_prefix(const io::TensorFile& f, const std::string& prefix) {
  std::map<std::string, Tensor> out;
  for (const auto& [name, t] : f.tensors)
    if (name.rfind(prefix, 0) == 0) out.emplace(name.substr(prefix.size()), t);
  return out;
}

constexpr double kEps32 = std::numeric_limits<float>::epsilon();
constexpr double kEps64 = std::numeric_limits<double>::epsilon();
// Room for the errors' own spread around eps times the condition: with a factor
// of 1, the worst float32 tensor of these goldens used 1.0 of its bound (and the
// median 0.1) in the release build on an AVX-512 EPYC.
constexpr double kSafety = 4;

// How a step's tensors are judged, under the names the file gives them: within
// rtol * max |want| (+ atol); within bounds[name] + kSafety * kEps32 * max |want|
// (+ atol); or not at all but their max errors kept in `errors`.
struct Judge {
  double rtol = 0;
  const std::map<std::string, double>* bounds = nullptr;
  std::map<std::string, double>* errors = nullptr;
};

// `atol` is added to the bound (for tensors whose true value is zero, see below).
inline void expect_close(const Tensor& got, const Tensor& want, const Judge& judge, const std::string& what,
                         double atol = 0) {
  ASSERT_TRUE(got.defined()) << what << " was not computed";
  ASSERT_EQ(got.numel(), want.numel()) << what << ": got " << got.shape().str() << ", want " << want.shape().str();
  const std::vector<double> g = got.to(DType::F64).to_vector<double>(), w = want.to(DType::F64).to_vector<double>();
  double scale = 0, err = 0;
  size_t worst = 0;
  for (size_t i = 0; i < w.size(); ++i) {
    scale = std::max(scale, std::abs(w[i]));
    if (!(std::abs(g[i] - w[i]) <= err)) err = std::abs(g[i] - w[i]), worst = i;  // NaN counts as worst
  }
  if (judge.errors) {
    judge.errors->insert_or_assign(what, err);
    return;
  }
  const double bound = (judge.bounds ? judge.bounds->at(what) + kSafety * kEps32 * scale : judge.rtol * scale) + atol;
  EXPECT_LE(err, bound) << what << ": max error " << err << " at element " << worst << " (got " << g[worst]
                        << ", want " << w[worst] << "), scale " << scale << ", bound " << bound;
}

// Every parameter of `model` has a gradient "<grad_prefix><name>" in the file that
// matches, the file has no gradient the model lacks, and every buffer matches
// "<buffer_prefix><name>" (integer buffers exactly). `inputs` names gradients of
// the file that belong to inputs (checked by the caller), not to parameters.
// Gradients also get an absolute allowance of a fraction of the largest gradient
// in the file: some are exactly zero in theory (a bias followed by a norm without
// affine parameters) and only float noise on both sides.
inline void expect_model_matches(const nn::Module& model, const io::TensorFile& file, const Judge& judge,
                                 const std::string& grad_prefix, const std::string& buffer_prefix,
                                 std::set<std::string> inputs = {}) {
  const auto grads = with_prefix(file, grad_prefix);
  std::set<std::string> checked = std::move(inputs);
  double largest = 0;
  for (const auto& [name, g] : grads)
    for (double v : g.to(DType::F64).to_vector<double>()) largest = std::max(largest, std::abs(v));
  const double noise = (judge.bounds ? kSafety * kEps32 : judge.rtol / 10) * largest;
  for (const auto& [name, p] : model.named_parameters()) {
    ASSERT_TRUE(grads.count(name)) << "no golden gradient for parameter " << name;
    expect_close(p.grad(), grads.at(name), judge, grad_prefix + name, noise);
    checked.insert(name);
  }
  for (const auto& [name, g] : grads)
    EXPECT_TRUE(checked.count(name)) << "the file has a gradient for " << name << ", which the model lacks";
  const auto buffers = with_prefix(file, buffer_prefix);
  EXPECT_EQ(buffers.size(), model.named_buffers().size()) << "buffer count";
  for (const auto& [name, b] : model.named_buffers()) {
    ASSERT_TRUE(buffers.count(name)) << "no golden value for buffer " << name;
    if (b.dtype() == DType::I64) {
      if (!judge.errors) {
        EXPECT_EQ(b.to_vector<int64_t>(), buffers.at(name).to_vector<int64_t>()) << name;
      }
    } else {
      expect_close(b, buffers.at(name), judge, buffer_prefix + name);
    }
  }
}

// The file with each floating-point value x, as float64, scaled by
// (1 + kEps32 * u), u in [-1, 1] a hash of x's bits: pseudo-random, but equal
// where the values are (a state_dict's aliases stay aliases).
inline io::TensorFile perturbed(const io::TensorFile& file) {
  io::TensorFile out = file;
  for (auto& [name, t] : out.tensors) {
    if (t.dtype() != DType::F32 && t.dtype() != DType::F64) continue;
    std::vector<double> v = t.to(DType::F64).to_vector<double>();
    for (double& x : v) {
      uint64_t z;  // splitmix64's finaliser
      std::memcpy(&z, &x, sizeof z);
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
      z ^= z >> 31;
      x *= 1 + kEps32 * (static_cast<double>(z >> 11) * 0x1p-52 - 1);
    }
    t = Tensor::from_vector(v, t.shape());
  }
  return out;
}

// One step from the file's inputs and weights, in `dtype` (the model converted
// before it loads them, so that float64 keeps perturbed() weights), judging what
// it computes with `judge`.
using Step = std::function<void(const io::TensorFile& file, DType dtype, const Judge& judge)>;

// Float64: within rtol64. Float32: within the bounds of the header's rule, from
// the errors of two float64 runs of `step`, on `file` and on perturbed(file).
inline void check_step(const io::TensorFile& file, DType dtype, double rtol64, const Step& step) {
  if (dtype == DType::F64) return step(file, dtype, Judge{rtol64});
  std::map<std::string, double> bounds, moved;
  step(file, DType::F64, Judge{0, nullptr, &bounds});
  step(perturbed(file), DType::F64, Judge{0, nullptr, &moved});
  for (auto& [name, err64] : bounds) err64 = kSafety * (kEps32 / kEps64 * err64 + moved.at(name));
  step(file, dtype, Judge{0, &bounds});
}

}  // namespace geograd::golden
