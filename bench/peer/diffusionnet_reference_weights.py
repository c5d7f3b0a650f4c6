#!/usr/bin/env python3
"""Turns the reference's pretrained human-segmentation weights
(nmwsharp/diffusion-net b1019b0,
experiments/human_segmentation_original/pretrained_models/human_seg_{hks,xyz}_4x128.pth:
4 blocks of width 128, dropout, face read-out, 8 classes) into a geograd DiffusionNet
checkpoint with the diffusionnet_human_seg preset's configuration, so that
`geograd eval` runs the reference's own model on any human_seg copy.

The state_dict keys are the reference's but for the MLPs': miniMLP_mlp_layer_000,
_001, _002 are nn::MLP's children 0, 3 and 6 (Linear, ReLU, Dropout, Linear, ReLU,
Dropout, Linear). Class names "1".."8": the reference's labels are the benchmark's
values minus 1, as geograd's are MeshCNN's .eseg values minus 1.

    python bench/peer/diffusionnet_reference_weights.py human_seg_hks_4x128.pth hks OUT.safetensors
"""
import json
import sys

import torch
from safetensors.torch import save_file

MLP_CHILDREN = {"000": "0", "001": "3", "002": "6"}


def main(pth, input_kind, out):
    state = torch.load(pth, map_location="cpu")
    tensors = {}
    for key, value in state.items():
        for ref, ours in MLP_CHILDREN.items():
            key = key.replace(f"mlp.miniMLP_mlp_layer_{ref}.", f"mlp.{ours}.")
        tensors[key] = value.detach().float().contiguous()
    config = {"task": "segmentation", "input": input_kind, "eigenpairs": 128, "hks_times": 16,
              "in_channels": 16 if input_kind == "hks" else 3, "out_channels": 8, "width": 128, "blocks": 4,
              "dropout": True, "gradient_rotations": True, "readout": "faces"}
    metadata = {"architecture": "diffusionnet", "config": json.dumps(config),
                "class_names": json.dumps([str(i) for i in range(1, 9)]), "normalization": "{}", "seed": "0",
                "geograd_version": "reference weights", "preset": "diffusionnet_human_seg",
                "source": pth.rsplit("/", 1)[-1] + " (nmwsharp/diffusion-net b1019b0)"}
    save_file(tensors, out, metadata=metadata)
    print(out, len(tensors), "tensors")


if __name__ == "__main__":
    main(*sys.argv[1:4])
