#!/usr/bin/env python3
"""Loads a geograd dgcnn-cls checkpoint into the reference's PyTorch DGCNN
(WangYueFt/dgcnn, DGCNN_SRC as for train_points_ref.py) and prints its test
accuracy on a `geograd sample` file: the check that our inference matches the
reference's, so that an accuracy gap lies in training.

    DGCNN_SRC=... /work/venv/bin/python bench/peer/eval_dgcnn_in_ref.py MODEL.safetensors SAMPLE.safetensors
"""
import json
import os
import sys
import types

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))


def main():
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    import numpy as np
    import torch
    from safetensors.numpy import load_file
    import train_points_ref as ref
    from point_recipes import RECIPES
    torch.set_num_threads(1)
    _, _, _, x_test, y_test, classes = ref.load_dataset(sys.argv[2], 1024)
    rec = RECIPES["dgcnn"](types.SimpleNamespace(k=20, epochs=1, model="dgcnn"), classes)
    ours = load_file(sys.argv[1])
    state = {}
    for name, like in rec.net.state_dict().items():
        # the reference's convN.1.* is its BatchNorm bnN.*, which geograd stores once
        key = name if name in ours else "bn%s.%s" % (name.split(".")[0][len("conv"):], name.split(".", 2)[2])
        state[name] = torch.from_numpy(ours[key]).reshape(like.shape).to(like.dtype)
    rec.net.load_state_dict(state)
    print(json.dumps(ref.evaluate(rec, x_test, y_test, 16, classes)))


if __name__ == "__main__":
    main()
