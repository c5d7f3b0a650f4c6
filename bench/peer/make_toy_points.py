"""A small synthetic point-cloud dataset in the layout `geograd sample` writes
(models/pointcloud/sample_export.h), for checking train_points_ref.py quickly.

usage: python make_toy_points.py OUT.safetensors [--per-class 12] [--points 256] [--seed 0]

Tensors: points (S, N, 3) float32, labels (S,) int32, split (S,) int32 (0 train, 1 test;
every fourth cloud of a class is a test cloud); metadata task, num_points, classes (JSON list).
Classes are surfaces a network can tell apart (sphere, cube, cylinder, cone), each
randomly stretched and rotated about y, then centred and scaled into the unit sphere.
"""
import argparse
import json

import numpy as np


def surface(kind, n, rng):
    if kind == "sphere":
        p = rng.normal(size=(n, 3))
        return p / np.linalg.norm(p, axis=1, keepdims=True)
    if kind == "cube":
        p = rng.uniform(-1, 1, size=(n, 3))
        axis = rng.integers(0, 3, size=n)
        p[np.arange(n), axis] = rng.choice([-1.0, 1.0], size=n)
        return p
    t = rng.uniform(0, 2 * np.pi, size=n)
    h = rng.uniform(-1, 1, size=n)
    r = np.ones(n) if kind == "cylinder" else (1 - h) / 2
    return np.stack([r * np.cos(t), h, r * np.sin(t)], axis=1)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--per-class", type=int, default=12)
    ap.add_argument("--points", type=int, default=256)
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args()
    from safetensors.numpy import save_file
    rng = np.random.default_rng(a.seed)
    names = ["sphere", "cube", "cylinder", "cone"]
    clouds, labels, split = [], [], []
    for c, kind in enumerate(names):
        for i in range(a.per_class):
            p = surface(kind, a.points, rng) * rng.uniform(0.6, 1.4, size=3)
            th = rng.uniform(0, 2 * np.pi)
            rot = np.array([[np.cos(th), 0, np.sin(th)], [0, 1, 0], [-np.sin(th), 0, np.cos(th)]])
            p = (p @ rot) + 0.01 * rng.normal(size=p.shape)
            p -= p.mean(axis=0)
            p /= np.linalg.norm(p, axis=1).max()
            clouds.append(p.astype(np.float32))
            labels.append(c)
            split.append(1 if i % 4 == 3 else 0)
    save_file({"points": np.stack(clouds), "labels": np.array(labels, dtype=np.int32),
               "split": np.array(split, dtype=np.int32)}, a.out,
              metadata={"task": "cls", "num_points": str(a.points), "classes": json.dumps(names)})


if __name__ == "__main__":
    main()
