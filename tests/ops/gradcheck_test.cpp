// Finite-difference gradcheck for every registered op (the ops.def of ops/, mesh/,
// points/, recon/, spectral/ and graph/). A registered op without a case here fails
// RegistryIsCovered, so no op slips in untested.
// Composites are checked too, since a composite is only as right as its parts.
#include <gtest/gtest.h>

#include <iterator>
#include <map>
#include <set>

#include "geograd/autograd/gradcheck.h"
#include "geograd/core/random.h"
#include "geograd/graph/segment_softmax.h"
#include "geograd/graph/spmm.h"
#include "geograd/mesh/mesh_conv.h"
#include "geograd/mesh/mesh_pool.h"
#include "geograd/ops/fused_linear_norm.h"
#include "geograd/ops/ops.h"
#include "geograd/points/edge_conv.h"
#include "geograd/points/interpolate.h"
#include "geograd/recon/inclusion_score.h"
#include "geograd/recon/triangle_shape.h"
#include "geograd/recon/lift.h"
#include "geograd/spectral/sparse_product.h"
#include "geograd/spectral/spectral_diffusion.h"
#include "ops/gradcheck_cases.h"

using namespace geograd;
using namespace geograd::testing;

namespace {
// Each layer's list of the ops it registers (record() takes no other).
constexpr const char* registered_op_names[] = {
#define GEOGRAD_OP(T) ops::T::name,
#include "geograd/ops/ops.def"
#include "geograd/mesh/ops.def"
#include "geograd/points/ops.def"
#include "geograd/recon/ops.def"
#include "geograd/spectral/ops.def"
#include "geograd/graph/ops.def"
#undef GEOGRAD_OP
};
constexpr size_t num_registered_ops = std::size(registered_op_names);
}  // namespace

TEST(Gradcheck, RegistryIsCovered) {
  std::set<std::string> cased;
  for (const auto& c : op_cases()) cased.insert(c.op);
  for (const char* name : registered_op_names)
    EXPECT_TRUE(cased.count(name)) << "registered op '" << name << "' has no gradcheck case";
  std::set<std::string> names(std::begin(registered_op_names), std::end(registered_op_names));
  EXPECT_EQ(names.size(), num_registered_ops) << "two ops share a name";
  for (const auto& c : op_cases())
    EXPECT_TRUE(names.count(c.op) || c.composite) << "case '" << c.label << "' names unknown op '" << c.op << "'";
}

class OpGradcheck : public ::testing::TestWithParam<GradCase> {};

TEST_P(OpGradcheck, MatchesFiniteDifferences) {
  const GradCase& c = GetParam();
  manual_seed(42);
  std::vector<Tensor> inputs = c.make_inputs();
  const GradcheckResult r = gradcheck(c.fn, inputs, c.options);
  EXPECT_TRUE(r.ok) << c.label << ": " << r.message;
}

INSTANTIATE_TEST_SUITE_P(AllOps, OpGradcheck, ::testing::ValuesIn(op_cases()),
                         [](const ::testing::TestParamInfo<GradCase>& info) { return info.param.label; });
