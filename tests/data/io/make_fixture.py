#!/usr/bin/env python3
"""Writes fixture.safetensors with the reference `safetensors` package.

The C++ test tests/io/safetensors_fixture_test.cpp reads it and checks every value
against the same recipe (tests/io/fixture_recipe.cpp); scripts/
check_safetensors_interop.py runs the other direction. Keep the three in step.
Values are chosen to be exactly reproducible in C++: small integers, dyadic
fractions, i/7 in float64 (one correctly rounded division), and float32 specials.

    /work/venv/bin/python tests/data/io/make_fixture.py [OUT]
"""
import os
import sys

import numpy as np
from safetensors.numpy import save_file


def fixture_tensors():
    f32_max = np.finfo(np.float32).max
    return {
        "weights": ((np.arange(12) - 6) / 4).astype(np.float32).reshape(3, 4),
        "coords": (np.arange(12, dtype=np.float64) / 7.0).reshape(2, 3, 2),
        "faces": (np.arange(12, dtype=np.int32) * 3 - 5).reshape(4, 3),
        "big": np.array([-(2**63), -1, 2**62 + 1, 2**63 - 1], dtype=np.int64),
        "scalar": np.array(0.1, dtype=np.float32),
        "empty": np.zeros((0, 5), dtype=np.float32),
        "deep": (np.arange(12, dtype=np.float64) * 0.5 - 3).reshape(1, 2, 1, 3, 1, 2),
        "special": np.array([np.nan, np.inf, -np.inf, -0.0, 1e-40, f32_max], dtype=np.float32),
        "encoder.layer.0.bias": np.arange(5, dtype=np.float32),
    }


def fixture_metadata():
    return {
        "format": "geograd-fixture-v1",
        "config": '{"k": 16, "classes": ["chair", "table"]}',
        "unicode": "M\u00f6bius strip \u2014 \u2713 \u5f62\u72b6",
        "escapes": 'tab\there "quoted" back\\slash\nnewline',
    }


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "fixture.safetensors")
    save_file(fixture_tensors(), out, metadata=fixture_metadata())
    print(f"wrote {out}", file=sys.stderr)


if __name__ == "__main__":
    main()
