#include "geograd/autograd/gradcheck.h"

#include <cmath>
#include <sstream>

#include "geograd/autograd/grad_mode.h"
#include "geograd/core/random.h"

namespace geograd {
namespace {
// L = sum(w * out), as the ops mul then sum compute it: each product rounded, then
// added in element order.
double weighted_sum(const Tensor& out, const Tensor& w) {
  const int64_t n = out.numel();
  const double* po = out.data<double>();
  const double* pw = w.data<double>();
  std::vector<double> products(n);
  for (int64_t i = 0; i < n; ++i) products[i] = po[i] * pw[i];
  double sum = 0;
  for (double p : products) sum += p;
  return sum;
}
}  // namespace

GradcheckResult gradcheck(const GradcheckFn& f, const std::vector<Tensor>& inputs, const GradcheckOptions& opt) {
  for (const Tensor& t : inputs)
    GEOGRAD_CHECK(!t.defined() || !t.requires_grad() || t.dtype() == DType::F64,
                  "gradcheck: inputs that require grad must be float64");
  // Fixed weights so the scalar depends on every output element differently.
  Tensor weights;
  {
    NoGradGuard guard;
    Tensor probe = f(inputs);
    Rng rng(1234);
    weights = Tensor::empty(probe.shape(), DType::F64);
    for (int64_t i = 0; i < weights.numel(); ++i) weights.data<double>()[i] = rng.uniform(0.5, 1.5);
  }
  auto scalar = [&](const std::vector<Tensor>& in) { return weighted_sum(f(in), weights); };

  for (const Tensor& t : inputs)
    if (t.defined()) t.impl()->grad.reset();
  f(inputs).backward(weights);  // dL/d out = w

  GradcheckResult res;
  NoGradGuard guard;
  for (size_t k = 0; k < inputs.size(); ++k) {
    const Tensor& x = inputs[k];
    if (!x.defined() || !x.requires_grad()) continue;
    Tensor analytic = x.grad();
    double* p = x.data<double>();
    for (int64_t i = 0; i < x.numel(); ++i) {
      const double orig = p[i];
      p[i] = orig + opt.eps;
      const double up = scalar(inputs);
      p[i] = orig - opt.eps;
      const double down = scalar(inputs);
      p[i] = orig;
      const double numeric = (up - down) / (2 * opt.eps);
      const double a = analytic.defined() ? analytic.data<double>()[i] : 0.0;
      const double err = std::abs(a - numeric);
      res.max_abs_error = std::max(res.max_abs_error, err);
      if ((err > opt.atol + opt.rtol * std::abs(numeric) || std::isnan(a)) && res.ok) {
        res.ok = false;
        std::ostringstream s;
        s << "input " << k << " " << x.shape().str() << " element " << i << ": analytic " << a << ", numeric "
          << numeric;
        res.message = s.str();
      }
    }
  }
  return res;
}

}  // namespace geograd
