// Gradcheck cases: softmax, log_softmax and the losses (all composites).
#include "geograd/core/random.h"
#include "geograd/ops/activation.h"
#include "geograd/ops/elementwise.h"
#include "geograd/ops/loss.h"
#include "ops/op_case.h"

namespace geograd::testing {

namespace {
GradCase composite(const std::string& op, const std::string& label, std::function<Inputs()> inputs, GradcheckFn fn) {
  return op_case(op, label, std::move(inputs), std::move(fn), true);
}

// pred (requires grad) and a target that differs from it by 0.2 .. 1 in
// magnitude everywhere, so |pred - target| stays away from its kink.
Inputs pred_and_target(const Shape& s) {
  Tensor pred = rand_input(s);
  Tensor target = away_from_zero(s).detach();
  for (int64_t i = 0; i < pred.numel(); ++i) target.data<double>()[i] += pred.data<double>()[i];
  return {pred, target};
}
}  // namespace

void add_loss_cases(std::vector<GradCase>& v) {
  v.push_back(composite("softmax", "softmax_dim1", [] { return Inputs{rand_input({3, 4}, -3, 3)}; },
                        [](const Inputs& in) { return softmax(in[0], 1); }));
  v.push_back(composite("log_softmax", "log_softmax_dim0", [] { return Inputs{rand_input({3, 4}, -3, 3)}; },
                        [](const Inputs& in) { return log_softmax(in[0], 0); }));
  v.push_back(composite("cross_entropy", "cross_entropy_weights_ignore_smoothing",
                        [] {
                          return Inputs{rand_input({6, 4}, -2, 2), ints({0, 3, -100, 2, 1, 3}, {6}),
                                        constant({4}, 0.5, 2.0)};
                        },
                        [](const Inputs& in) {
                          CrossEntropyOptions o;
                          o.weights = in[2], o.label_smoothing = 0.2;
                          return cross_entropy(in[0], in[1], o);
                        }));
  v.push_back(composite("cross_entropy", "cross_entropy_segmentation_sum",
                        [] { return Inputs{rand_input({2, 3, 4}, -2, 2), ints({0, 1, 3, 2, 1, 1}, {2, 3})}; },
                        [](const Inputs& in) {
                          CrossEntropyOptions o;
                          o.ignore_index = 1, o.label_smoothing = 0.1, o.reduction = Reduction::Sum;
                          return cross_entropy(in[0], in[1], o);
                        }));
  v.push_back(composite("nll_loss", "nll_loss_weights",
                        [] { return Inputs{rand_input({5, 3}), ints({2, 0, 1, 1, -100}, {5}), constant({3}, 0.5, 2.0)}; },
                        [](const Inputs& in) { return nll_loss(in[0], in[1], {in[2]}); }));
  v.push_back(composite("mse_loss", "mse_loss", [] { return pred_and_target({3, 4}); },
                        [](const Inputs& in) { return mse_loss(in[0], in[1]); }));
  v.push_back(composite("l1_loss", "l1_loss_sum", [] { return pred_and_target({3, 4}); },
                        [](const Inputs& in) { return l1_loss(in[0], in[1], Reduction::Sum); }));
  v.push_back(composite("smooth_l1_loss", "smooth_l1_loss", [] { return pred_and_target({3, 4}); },
                        [](const Inputs& in) { return smooth_l1_loss(in[0], in[1], 0.6); }));
  v.push_back(composite("bce_with_logits", "bce_with_logits_pos_weight",
                        [] { return Inputs{rand_input({4, 3}, -3, 3), constant({4, 3}, 0, 1), rand_input({3}, 0.5, 3)}; },
                        [](const Inputs& in) { return bce_with_logits(in[0], in[1], in[2]); }));
  v.push_back(composite("clamped_l1_loss", "clamped_l1_loss", [] { return pred_and_target({4, 5}); },
                        [](const Inputs& in) { return clamped_l1_loss(in[0], in[1], 0.5); }));
}

}  // namespace geograd::testing
