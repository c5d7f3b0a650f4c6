#!/usr/bin/env python3
"""Checks that geograd's safetensors files and Python's `safetensors` agree, both ways.

  C++ -> Python  the io test binary writes the fixture recipe
                 (SafetensorsInterop.WritesTheRecipe with GEOGRAD_INTEROP_OUT set);
                 Python's safetensors (numpy and torch) must read back exactly the
                 values of tests/data/io/make_fixture.py, and the file's layout must
                 be the reference writer's (same tensor order, offsets, padding).
  Python -> C++  `geograd info --json` on a file Python just wrote must report the
                 same tensors (name, dtype, shape) and metadata.

Not a ctest (it needs the venv with numpy, torch and safetensors):
    /work/venv/bin/python scripts/check_safetensors_interop.py [--build-dir build]
Exits 0 when everything matches, 1 with a list of mismatches otherwise.
"""
import argparse
import importlib.util
import json
import os
import struct
import subprocess
import sys
import tempfile

import numpy as np
import safetensors.numpy
import safetensors.torch

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def load_recipe():
    path = os.path.join(ROOT, "tests", "data", "io", "make_fixture.py")
    spec = importlib.util.spec_from_file_location("make_fixture", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.fixture_tensors(), module.fixture_metadata()


def split(data):
    """(header as ordered (key, value) pairs, header length, data section)."""
    n = struct.unpack("<Q", data[:8])[0]
    pairs = json.loads(data[8 : 8 + n].decode("utf-8"), object_pairs_hook=lambda p: p)
    return pairs, n, data[8 + n :]


def same_values(want, got):
    if want.dtype != got.dtype or want.shape != got.shape:
        return False
    if want.dtype.kind == "f":
        return bool(np.array_equal(want, got, equal_nan=True)) and bool(
            np.array_equal(np.signbit(want), np.signbit(got))
        )
    return bool(np.array_equal(want, got))


def check_cpp_to_python(build_dir, tensors, metadata, errors):
    binary = os.path.join(build_dir, "tests", "geograd_io_tests")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "from_cpp.safetensors")
        env = dict(os.environ, GEOGRAD_INTEROP_OUT=out)
        run = subprocess.run(
            [binary, "--gtest_filter=SafetensorsInterop.WritesTheRecipe"],
            env=env, capture_output=True, text=True,
        )
        if run.returncode != 0 or not os.path.exists(out):
            errors.append(f"{binary} failed to write {out}:\n{run.stdout}{run.stderr}")
            return
        loaded = safetensors.numpy.load_file(out)
        for name, want in tensors.items():
            if name not in loaded:
                errors.append(f"C++ file lacks tensor {name}")
            elif not same_values(want, loaded[name]):
                errors.append(f"tensor {name}: Python read {loaded[name]!r}, expected {want!r}")
        if set(loaded) != set(tensors):
            errors.append(f"unexpected tensors in the C++ file: {sorted(set(loaded) - set(tensors))}")
        with safetensors.safe_open(out, framework="np") as f:
            if f.metadata() != metadata:
                errors.append(f"metadata: Python read {f.metadata()}, expected {metadata}")
        torch_loaded = safetensors.torch.load_file(out)
        if sorted(torch_loaded) != sorted(tensors):
            errors.append("torch's loader sees different tensor names")

        ours, ours_n, ours_data = split(open(out, "rb").read())
        ref, ref_n, ref_data = split(safetensors.numpy.save(tensors, metadata=metadata))
        # The reference writes __metadata__ in hash-map order; everything else must match.
        strip = lambda pairs: [(k, v) for k, v in pairs if k != "__metadata__"]
        if strip(ours) != strip(ref):
            errors.append(f"tensor entries differ from the reference writer:\n  ours {strip(ours)}\n  ref  {strip(ref)}")
        if ours_n != ref_n or ours_n % 8:
            errors.append(f"header length {ours_n}, reference {ref_n} (must be a multiple of 8)")
        if ours_data != ref_data:
            errors.append("data sections differ from the reference writer")


def check_python_to_cpp(build_dir, tensors, metadata, errors):
    binary = os.path.join(build_dir, "apps", "geograd")
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "from_python.safetensors")
        safetensors.numpy.save_file(tensors, path, metadata=metadata)
        run = subprocess.run([binary, "info", "--json", path], capture_output=True, text=True)
        if run.returncode != 0:
            errors.append(f"geograd info failed ({run.returncode}): {run.stderr}")
            return
        info = json.loads(run.stdout)
        seen = {t["name"]: (t["dtype"], tuple(t["shape"])) for t in info["tensors"]}
        codes = {np.dtype(np.float32): "F32", np.dtype(np.float64): "F64",
                 np.dtype(np.int32): "I32", np.dtype(np.int64): "I64"}
        want = {name: (codes[t.dtype], t.shape) for name, t in tensors.items()}
        if seen != want:
            errors.append(f"geograd info sees {seen}, expected {want}")
        if info["metadata"] != metadata:
            errors.append(f"geograd info metadata {info['metadata']}, expected {metadata}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build-dir", default=os.path.join(ROOT, "build"),
                        help="CMake build directory holding tests/geograd_io_tests and apps/geograd")
    args = parser.parse_args()
    tensors, metadata = load_recipe()
    errors = []
    check_cpp_to_python(args.build_dir, tensors, metadata, errors)
    check_python_to_cpp(args.build_dir, tensors, metadata, errors)
    for e in errors:
        print(f"interop: {e}", file=sys.stderr)
    print("interop: " + ("FAILED" if errors else "ok: geograd and Python safetensors agree both ways"),
          file=sys.stderr)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
