#pragma once
// What every golden test against PyTorch needs: the committed files, tensors by
// name prefix, and a max-norm relative comparison (max |got - want| <= rtol *
// max |want|, in float64, so an entry near zero is not held to a relative bound
// it cannot meet in float32). Generators: tests/golden/make_*goldens.py.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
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

// `atol` is added to the bound (for tensors whose true value is zero, see below).
inline void expect_close(const Tensor& got, const Tensor& want, double rtol, const std::string& what,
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
  EXPECT_LE(err, rtol * scale + atol) << what << ": max error " << err << " at element " << worst << " (got " << g[worst]
                               << ", want " << w[worst] << "), scale " << scale;
}

// Every parameter of `model` has a gradient "<grad_prefix><name>" in the file that
// matches, the file has no gradient the model lacks, and every buffer matches
// "<buffer_prefix><name>" (integer buffers exactly). `inputs` names gradients of
// the file that belong to inputs (checked by the caller), not to parameters.
// Gradients also get an absolute allowance of rtol / 10 of the largest gradient
// in the file: some are exactly zero in theory (a bias followed by a norm without
// affine parameters) and only float noise on both sides.
inline void expect_model_matches(const nn::Module& model, const io::TensorFile& file, double rtol,
                                 const std::string& grad_prefix, const std::string& buffer_prefix,
                                 std::set<std::string> inputs = {}) {
  const auto grads = with_prefix(file, grad_prefix);
  std::set<std::string> checked = std::move(inputs);
  double largest = 0;
  for (const auto& [name, g] : grads)
    for (double v : g.to(DType::F64).to_vector<double>()) largest = std::max(largest, std::abs(v));
  for (const auto& [name, p] : model.named_parameters()) {
    ASSERT_TRUE(grads.count(name)) << "no golden gradient for parameter " << name;
    expect_close(p.grad(), grads.at(name), rtol, grad_prefix + name, rtol / 10 * largest);
    checked.insert(name);
  }
  for (const auto& [name, g] : grads)
    EXPECT_TRUE(checked.count(name)) << "the file has a gradient for " << name << ", which the model lacks";
  const auto buffers = with_prefix(file, buffer_prefix);
  EXPECT_EQ(buffers.size(), model.named_buffers().size()) << "buffer count";
  for (const auto& [name, b] : model.named_buffers()) {
    ASSERT_TRUE(buffers.count(name)) << "no golden value for buffer " << name;
    if (b.dtype() == DType::I64)
      EXPECT_EQ(b.to_vector<int64_t>(), buffers.at(name).to_vector<int64_t>()) << name;
    else
      expect_close(b, buffers.at(name), rtol, buffer_prefix + name);
  }
}

}  // namespace geograd::golden
