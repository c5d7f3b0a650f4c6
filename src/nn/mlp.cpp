#include "geograd/nn/mlp.h"

#include "geograd/nn/dropout.h"
#include "geograd/nn/linear.h"

namespace geograd::nn {

MLP::MLP(const std::vector<int64_t>& widths, const MLPOptions& options) {
  GEOGRAD_CHECK(widths.size() >= 2, "MLP: need at least an input and an output width, got ", widths.size(),
                " widths");
  for (size_t i = 0; i + 1 < widths.size(); ++i) {
    push_back(std::make_shared<Linear>(widths[i], widths[i + 1], options.bias));
    if (i + 2 == widths.size() && !options.activate_last) break;
    if (options.norm) push_back(options.norm(widths[i + 1]));
    push_back(std::make_shared<Activation>(options.activation));
    if (options.dropout > 0) push_back(std::make_shared<Dropout>(options.dropout));
  }
}

}  // namespace geograd::nn
