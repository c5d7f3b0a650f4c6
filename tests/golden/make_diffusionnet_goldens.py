#!/usr/bin/env python3
"""Writes tests/golden/data/diffusionnet_{global_mean,faces}.safetensors for
tests/golden/diffusionnet_golden_test.cpp (CI never runs this): one forward and
backward pass of the reference DiffusionNet (nmwsharp/diffusion-net at b1019b0,
src/diffusion_net/layers.py, used as it is) on one real mesh,
data/shrec_16_mini/alien/test/T124.obj (250 vertices), with the reference's own
operators for it (32 eigenpairs, from tests/golden/data/spectral_operators.safetensors,
which make_spectral_goldens.py wrote with the reference's compute_operators).

  diffusionnet_global_mean  HKS input (the reference's compute_hks_autoscale, 16 times),
                            width 12, 4 blocks, 5 outputs, global_mean read-out,
                            with_gradient_rotations=True (the default), no dropout
  diffusionnet_faces        xyz input (the vertices, rotated by a fixed random
                            rotation as utils.random_rotate_points does), width 8,
                            4 blocks, 4 outputs, faces read-out,
                            with_gradient_rotations=False, no dropout
Weights are drawn in float32 (diffusion times uniform in [0, 0.05], one of them 0,
which the forward clamps to 1e-8), the pass runs in float64. Loss = sum(output * R).

Tensors: input, R, mass, evals, evecs, gradX / gradY as CSR (NAME.row_offsets,
NAME.columns int32, NAME.values), faces int32, state.<name> (geograd's names: the
MLP's miniMLP_mlp_layer_00i are nn::MLP's children 0, 2, 4), output, loss,
grad.input, grad.<param>.

    DIFFNET_SRC=.../diffusion-net/src /work/venv-peer/bin/python tests/golden/make_diffusionnet_goldens.py
"""
import os
import sys

import numpy as np
import torch
from safetensors.numpy import load_file, save_file

HERE = os.path.dirname(os.path.abspath(__file__))
OPERATORS = os.path.join(HERE, "data", "spectral_operators.safetensors")


def sparse(ops, name, n):
    rows = np.repeat(np.arange(n), np.diff(ops[name + ".row_offsets"]))
    idx = torch.tensor(np.stack([rows, ops[name + ".columns"]]), dtype=torch.long)
    return torch.sparse_coo_tensor(idx, torch.tensor(ops[name + ".values"]), (n, n)).coalesce()


def geograd_name(name):
    for i, child in enumerate(("0", "2", "4")):
        name = name.replace(f"mlp.miniMLP_mlp_layer_00{i}.", f"mlp.{child}.")
    return name


def randomize(model, gen):
    with torch.no_grad():
        for name, p in model.named_parameters():
            if name.endswith("diffusion_time"):
                p.copy_(torch.rand(p.shape, generator=gen) * 0.05)
                p[0] = 0
            else:
                fan_in = p.shape[-1]
                p.copy_((torch.rand(p.shape, generator=gen) * 2 - 1) / fan_in ** 0.5)


def golden(name, model, x, ops, gen, description):
    randomize(model, gen)
    model.double()
    state = {f"state.{geograd_name(k)}": v.detach().clone() for k, v in model.state_dict().items()}
    n = x.shape[0]
    mass = torch.tensor(ops["mass"])
    evals = torch.tensor(ops["evals"])
    evecs = torch.tensor(ops["evecs"])
    gx, gy = sparse(ops, "gradX", n), sparse(ops, "gradY", n)
    faces = torch.tensor(ops["faces"].astype(np.int64))
    x = x.clone().requires_grad_(True)
    out = model(x, mass, evals=evals, evecs=evecs, gradX=gx, gradY=gy, faces=faces)
    out = out.reshape(-1, out.shape[-1])
    R = (torch.rand(out.shape, generator=gen) * 2 - 1).double()
    loss = (out * R).sum()
    loss.backward()
    tensors = {"input": x.detach(), "R": R, "output": out.detach(), "loss": loss.detach(), "grad.input": x.grad}
    tensors.update(state)
    tensors.update({f"grad.{geograd_name(k)}": p.grad for k, p in model.named_parameters()})
    for key in ("mass", "evals", "evecs", "faces", "gradX.row_offsets", "gradX.columns", "gradX.values",
                "gradY.row_offsets", "gradY.columns", "gradY.values"):
        tensors[key] = ops[key]
    tensors = {k: np.ascontiguousarray(v.numpy() if torch.is_tensor(v) else v) for k, v in tensors.items()}
    path = os.path.join(HERE, "data", name + ".safetensors")
    save_file(tensors, path, metadata={"description": description, "torch_version": torch.__version__,
                                       "reference": "nmwsharp/diffusion-net b1019b0"})
    print(f"wrote {path}: loss {tensors['loss'].item():.12f}")


def main():
    sys.path.insert(0, os.environ["DIFFNET_SRC"])
    from diffusion_net import layers, utils
    ops = load_file(OPERATORS)
    gen = torch.Generator().manual_seed(0)

    model = layers.DiffusionNet(C_in=16, C_out=5, C_width=12, N_block=4, outputs_at="global_mean", dropout=False)
    golden("diffusionnet_global_mean", model, torch.tensor(ops["hks"]), ops, gen,
           "DiffusionNet, HKS input, width 12, 4 blocks, global_mean, gradient rotations")

    rotation = torch.tensor(utils.random_rotation_matrix(np.random.RandomState(3)))
    xyz = torch.matmul(torch.tensor(ops["vertices"]), rotation)
    model = layers.DiffusionNet(C_in=3, C_out=4, C_width=8, N_block=4, outputs_at="faces", dropout=False,
                                with_gradient_rotations=False)
    golden("diffusionnet_faces", model, xyz, ops, gen,
           "DiffusionNet, rotated xyz input, width 8, 4 blocks, faces, no gradient rotations")


if __name__ == "__main__":
    main()
