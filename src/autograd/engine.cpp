// Reverse-mode backward: iterative topological sort of the nodes reachable from
// the root, then one pass in reverse order accumulating gradients. Recursion is
// avoided on purpose: graphs of deep networks would overflow the stack.
#include <atomic>
#include <unordered_map>

#include "geograd/autograd/grad_mode.h"
#include "geograd/autograd/node.h"
#include "geograd/tensor/kernels.h"

namespace geograd {

namespace {
thread_local bool g_grad_enabled = true;
std::atomic<int64_t> g_nodes_created{0};

// True when nothing but `g` itself reaches its values: no other handle to its
// TensorImpl (another input's gradient, an op's saved tensor, the caller's seed)
// and no other view of its buffer.
bool uniquely_owned(const Tensor& g) {
  return g.impl().use_count() == 1 && g.impl()->buffer.use_count() == 1;
}

// Adds g into slot. The first gradient reaching a slot becomes the slot when
// nothing else holds it; otherwise it is copied, since later gradients are added
// into the slot in place.
void accumulate(std::shared_ptr<TensorImpl>& slot, Tensor&& g) {
  if (!slot) {
    slot = uniquely_owned(g) ? g.impl() : g.clone().impl();
  } else {
    Tensor acc(slot);
    kernels::add_inplace(acc, g);
  }
  g = Tensor();
}

// Owning pointers: releasing a node drops its inputs, which may be the last
// owners of nodes further down the order.
std::vector<std::shared_ptr<Node>> topological_order(const std::shared_ptr<Node>& root) {
  // Post-order DFS with an explicit stack; the result lists a node after all
  // nodes that feed it, so we walk it backwards.
  std::vector<std::shared_ptr<Node>> order;
  std::unordered_map<Node*, bool> visited;
  std::vector<std::pair<std::shared_ptr<Node>, size_t>> stack{{root, 0}};
  visited[root.get()] = true;
  while (!stack.empty()) {
    auto& [node, next] = stack.back();
    GEOGRAD_CHECK(!node->released, "backward through a graph that was already released (op '",
                  node->name(), "'): call backward() once per forward pass");
    if (next < node->inputs.size()) {
      const auto& in = node->inputs[next++];
      if (in && in->grad_fn && !visited[in->grad_fn.get()]) {
        visited[in->grad_fn.get()] = true;
        stack.emplace_back(in->grad_fn, 0);
      }
    } else {
      order.push_back(node);
      stack.pop_back();
    }
  }
  return order;
}
}  // namespace

bool grad_enabled() { return g_grad_enabled; }
void set_grad_enabled(bool on) { g_grad_enabled = on; }

Node::Node() { g_nodes_created.fetch_add(1, std::memory_order_relaxed); }
int64_t Node::total_created() { return g_nodes_created.load(); }

void Node::teardown_inputs() {
  thread_local std::vector<std::shared_ptr<Node>>* pending = nullptr;
  std::vector<std::shared_ptr<Node>> local;
  const bool outermost = pending == nullptr;
  if (outermost) pending = &local;
  for (auto& in : inputs)
    if (in && in.use_count() == 1 && in->grad_fn && in->grad_fn.use_count() == 1)
      pending->push_back(std::move(in->grad_fn));
  inputs.clear();
  if (outermost) {
    while (!local.empty()) {
      std::shared_ptr<Node> n = std::move(local.back());
      local.pop_back();
      n.reset();  // its destructor appends its own inputs to `local`
    }
    pending = nullptr;
  }
}

void Tensor::backward(const Tensor& seed) const {
  GEOGRAD_CHECK(defined(), "backward() on an undefined tensor");
  GEOGRAD_CHECK(requires_grad() || impl_->grad_fn,
                "backward() on a tensor that does not require grad (no input of its graph requires grad)");
  Tensor g = seed;
  if (!g.defined()) {
    GEOGRAD_CHECK(numel() == 1, "backward() on a tensor of shape ", shape().str(),
                  " needs a seed gradient of the same shape (only one-element tensors default to 1)");
    g = Tensor::ones(shape(), dtype());
  }
  GEOGRAD_CHECK_SHAPE(g.shape() == shape() && g.dtype() == dtype(), "backward(): seed gradient ",
                      g.shape().str(), " ", dtype_name(g.dtype()), " does not match the tensor ",
                      shape().str(), " ", dtype_name(dtype()));
  NoGradGuard no_grad;
  if (!impl_->grad_fn) {  // a leaf: its gradient is the seed
    accumulate(impl_->grad, std::move(g));
    return;
  }
  const std::vector<std::shared_ptr<Node>> order = topological_order(impl_->grad_fn);
  std::unordered_map<Node*, std::shared_ptr<TensorImpl>> pending;
  // No copy of the seed: nothing accumulates into the root's slot (no node takes
  // the root's output), and a backward passing it through to an input is copied
  // there, since the caller still holds it.
  pending[impl_->grad_fn.get()] = g.impl();
  g = Tensor();
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    Node* node = it->get();
    auto found = pending.find(node);
    if (found == pending.end()) {  // no path carried a gradient here
      node->release();
      continue;
    }
    Tensor grad_out(found->second);
    pending.erase(found);
    uint64_t bits = 0;
    for (size_t i = 0; i < node->inputs.size(); ++i)
      if (node->inputs[i]) bits |= uint64_t{1} << i;
    std::vector<Tensor> grads = node->backward(grad_out, Needs(bits));
    grad_out = Tensor();  // so a gradient passed through as-is (add, reshape) can be taken over
    GEOGRAD_ASSERT(grads.size() == node->inputs.size());
    for (size_t i = 0; i < node->inputs.size(); ++i) {
      auto& in = node->inputs[i];
      if (!in) continue;
      GEOGRAD_CHECK(grads[i].defined(), "op '", node->name(), "' produced no gradient for input ", i);
      GEOGRAD_CHECK_SHAPE(grads[i].shape() == in->shape, "op '", node->name(), "': gradient for input ",
                          i, " has shape ", grads[i].shape().str(), ", input has ", in->shape.str());
      // Moved out, so the last of several inputs sharing one gradient can take it.
      if (in->grad_fn)
        accumulate(pending[in->grad_fn.get()], std::move(grads[i]));
      else
        accumulate(in->grad, std::move(grads[i]));
    }
    node->release();
  }
}

}  // namespace geograd
