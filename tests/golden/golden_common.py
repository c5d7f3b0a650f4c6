"""What the golden generators share (CI never runs them)."""


def gradients_and_buffers(model):
    """After backward: grad.<name> of every parameter and state_after.<name> of every
    buffer (e.g. BatchNorm running statistics), under PyTorch's names."""
    out = {f"grad.{k}": p.grad for k, p in model.named_parameters()}
    out.update({f"state_after.{k}": b.detach().clone() for k, b in model.named_buffers()})
    return out
