#include "geograd/ops/elementwise.h"
#include "ops/gradcheck_cases.h"

namespace geograd::testing {

namespace {
GradCase unary(const std::string& op, std::function<Tensor(const Tensor&)> f,
               std::function<Tensor()> input = [] { return away_from_zero({3, 4}); }) {
  return {op, op, [input] { return std::vector<Tensor>{input()}; },
          [f](const std::vector<Tensor>& in) { return f(in[0]); }};
}
GradCase binary(const std::string& op, const std::string& label, Shape a, Shape b,
                std::function<Tensor(const Tensor&, const Tensor&)> f, bool positive_b = false) {
  return {op, label,
          [a, b, positive_b] {
            return std::vector<Tensor>{rand_input(a), positive_b ? rand_input(b, 0.5, 1.5) : rand_input(b)};
          },
          [f](const std::vector<Tensor>& in) { return f(in[0], in[1]); }};
}
}  // namespace

void add_elementwise_cases(std::vector<GradCase>& v) {
  auto add_f = [](const Tensor& a, const Tensor& b) { return a + b; };
  auto sub_f = [](const Tensor& a, const Tensor& b) { return a - b; };
  auto mul_f = [](const Tensor& a, const Tensor& b) { return a * b; };
  auto div_f = [](const Tensor& a, const Tensor& b) { return a / b; };
  v.push_back(binary("add", "add", {3, 4}, {3, 4}, add_f));
  v.push_back(binary("add", "add_broadcast", {2, 3, 4}, {3, 1}, add_f));
  v.push_back(binary("sub", "sub_broadcast", {4}, {2, 3, 4}, sub_f));
  v.push_back(binary("mul", "mul_broadcast", {2, 1, 4}, {3, 1}, mul_f));
  v.push_back(binary("mul", "mul_scalar", {3, 4}, {}, mul_f));
  v.push_back(binary("div", "div_broadcast", {2, 3}, {3}, div_f, true));
  v.push_back(unary("neg", [](const Tensor& x) { return -x; }));
  v.push_back(unary("exp", [](const Tensor& x) { return exp(x); }));
  v.push_back(unary("log", [](const Tensor& x) { return log(x); }, [] { return rand_input({3, 4}, 0.3, 2.0); }));
  v.push_back(unary("sqrt", [](const Tensor& x) { return sqrt(x); }, [] { return rand_input({3, 4}, 0.3, 2.0); }));
  v.push_back(unary("abs", [](const Tensor& x) { return abs(x); }));
  v.push_back(unary("pow", [](const Tensor& x) { return pow(x, 2.5); }, [] { return rand_input({3, 4}, 0.3, 2.0); }));
  v.push_back(unary("clamp", [](const Tensor& x) { return clamp(x, -0.5, 0.6); }));
  v.push_back(unary("relu", [](const Tensor& x) { return relu(x); }));
  v.push_back(unary("leaky_relu", [](const Tensor& x) { return leaky_relu(x, 0.2); }));
  v.push_back(unary("elu", [](const Tensor& x) { return elu(x, 0.7); }));
  v.push_back(unary("gelu", [](const Tensor& x) { return gelu(x); }));
  v.push_back(unary("sigmoid", [](const Tensor& x) { return sigmoid(x * 4.0); }));
  v.push_back(unary("tanh", [](const Tensor& x) { return tanh(x * 2.0); }));
  v.push_back(unary("softplus", [](const Tensor& x) { return softplus(x * 3.0); }));
}

}  // namespace geograd::testing
