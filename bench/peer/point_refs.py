"""Where the point-model peers find their code: the shared peer scripts
(../../../shared/bench/peers, or $PEERS_DIR) go on sys.path, and the exported
yanx27/Pointnet_Pointnet2_pytorch tree ($POINTNET2_SRC, see setup_point_refs.sh)
is importable by module name. Imported by train_points_ref.py and bench_pointnet2.py.
"""
import importlib
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PEERS = os.path.abspath(os.environ.get("PEERS_DIR", os.path.join(HERE, "..", "..", "..", "shared", "bench", "peers")))
if PEERS not in sys.path:
    sys.path.insert(0, PEERS)


def yanx27_module(name):
    """A module of the exported yanx27 tree (provider, pointnet2_utils, pointnet2_cls_ssg, ...)
    and the tree's path. Its model files import pointnet2_utils by bare name, hence models/."""
    src = os.environ.get("POINTNET2_SRC")
    if not src or not os.path.isdir(os.path.join(src, "models")):
        raise SystemExit("set POINTNET2_SRC to the exported yanx27/Pointnet_Pointnet2_pytorch tree (got %r)" % src)
    for d in (src, os.path.join(src, "models")):
        if d not in sys.path:
            sys.path.insert(0, d)
    return importlib.import_module(name), src


def ref_commit(src):
    """The commit setup_point_refs.sh wrote beside an exported reference, if any."""
    for d in (src, os.path.dirname(src)):
        p = os.path.join(d, "COMMIT")
        if os.path.isfile(p):
            return open(p).read().strip()
    return None
