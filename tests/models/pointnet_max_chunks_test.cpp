// mlp_max_over_points: in eval the clouds run in chunks (about 2048 rows each);
// the result must equal max(run_mlp(x)) over the whole batch, including a last
// partial chunk, with and without a graph (gradients too). In training it is the
// unchunked path.
#include <gtest/gtest.h>

#include "geograd/autograd/grad_mode.h"
#include "geograd/core/random.h"
#include "geograd/models/pointnet/blocks.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/reduce.h"

using namespace geograd;
using namespace geograd::models::pointnet;

namespace {

void expect_near(const Tensor& a, const Tensor& b, double tol, const char* what) {
  ASSERT_EQ(a.shape(), b.shape()) << what;
  const auto av = a.to(DType::F64).to_vector<double>(), bv = b.to(DType::F64).to_vector<double>();
  for (size_t i = 0; i < av.size(); ++i) ASSERT_NEAR(av[i], bv[i], tol) << what << " element " << i;
}

std::shared_ptr<nn::MLP> eval_mlp() {
  manual_seed(3);
  auto mlp = shared_mlp({3, 8, 16});
  mlp->eval();
  manual_seed(9);
  for (auto& [name, buf] : mlp->named_buffers())
    if (name.find("running_") != std::string::npos) buf.copy_from(Tensor::uniform(buf.shape(), 0.5, 1.5));
  return mlp;
}

}  // namespace

TEST(MlpMaxOverPoints, EvalChunksMatchTheWholeBatch) {
  auto mlp = eval_mlp();
  manual_seed(4);
  // 1000 points: 2 clouds per chunk, so 5 clouds make chunks of 2, 2 and 1.
  const Tensor x = Tensor::normal(Shape{5, 1000, 3}, 0, 1);
  const Tensor whole = max(run_mlp(*mlp, x), {1});
  {
    NoGradGuard guard;
    expect_near(mlp_max_over_points(*mlp, x), whole, 1e-6, "no graph");
  }
  Tensor xc = x.clone().set_requires_grad(), xw = x.clone().set_requires_grad();
  const Tensor yc = mlp_max_over_points(*mlp, xc), yw = max(run_mlp(*mlp, xw), {1});
  expect_near(yc, whole, 1e-6, "with graph");
  const Tensor up = Tensor::normal(yc.shape(), 0, 1);
  sum(yc * up).backward();
  sum(yw * up).backward();
  expect_near(xc.grad(), xw.grad(), 1e-5, "input grad");
  EXPECT_GT(sum(abs(xw.grad())).item(), 0.1);  // the gradient reaches the input
}

TEST(MlpMaxOverPoints, TrainingIsTheWholeBatch) {
  manual_seed(3);
  auto a = shared_mlp({3, 8, 16});
  manual_seed(3);
  auto b = shared_mlp({3, 8, 16});
  manual_seed(4);
  const Tensor x = Tensor::normal(Shape{5, 1000, 3}, 0, 1);
  expect_near(mlp_max_over_points(*a, x), max(run_mlp(*b, x), {1}), 0, "training");
  expect_near(a->named_buffers()[0].second, b->named_buffers()[0].second, 0, "running statistics");
}

TEST(MlpMaxOverPoints, RejectsUnbatchedPoints) {
  auto mlp = eval_mlp();
  EXPECT_THROW(mlp_max_over_points(*mlp, Tensor::zeros(Shape{10, 3})), ShapeError);
}
