"""What PyG 2.8.1 needs of the installed PyTorch: torch 2.16 dropped torch.jit.script, which
PyG calls at import. Importing this module puts back a stand-in that returns its argument (the
scripted helpers then run as plain Python, as they do in eager mode anyway).

Run as a script it runs another peer script under the stand-in:
    python torch_compat.py SCRIPT.py [ARGS...]   (e.g. ../shared/bench/peers/bench_gcn.py)
"""
import os
import runpy
import sys

import torch

if not hasattr(torch.jit, "script"):
    torch.jit.script = lambda obj=None, *args, **kwargs: obj

if __name__ == "__main__":
    sys.argv = sys.argv[1:]
    sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))  # as running it directly would
    runpy.run_path(sys.argv[0], run_name="__main__")
