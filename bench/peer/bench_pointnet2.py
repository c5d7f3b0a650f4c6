"""PointNet++ classification timings, in the style of ../shared/bench/peers/bench_pointnet.py
(same timing helpers, one JSON line on stdout).

  --impl ssg : yanx27/Pointnet_Pointnet2_pytorch models/pointnet2_cls_ssg.py get_model(40, xyz only):
               SA(512, 0.2, 32) -> SA(128, 0.4, 64) -> SA(all) -> FC 512, 256 -> 40
  --impl msg : models/pointnet2_cls_msg.py get_model(40, xyz only)
Loss NLL, Adam lr 1e-3 wd 1e-4 (its train_classification.py). Reference code from $POINTNET2_SRC
(bench/peer/setup_point_refs.sh). Inputs: seeded random points on a sphere + noise, batch 16,
1024 points. Also reports the time inside the reference's farthest_point_sample and
query_ball_point during the timed calls (sampling and grouping dominate on CPU).
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from point_refs import ref_commit, yanx27_module  # noqa: E402  (also puts the shared peers on sys.path)
from bench_dgcnn import Timers  # noqa: E402
from common import emit, setup_threads, timeit  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--impl", choices=["ssg", "msg"], default="ssg")
    ap.add_argument("--mode", choices=["train", "infer"], default="train")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--batch", type=int, default=16)
    ap.add_argument("--points", type=int, default=1024)
    ap.add_argument("--reps", type=int, default=5)
    a = ap.parse_args()
    setup_threads(a.threads)
    import torch
    import torch.nn.functional as F
    torch.manual_seed(0)
    g = torch.Generator().manual_seed(3)
    B, N = a.batch, a.points
    pts = torch.randn(B, 3, N, generator=g)
    pts = pts / pts.norm(dim=1, keepdim=True) + 0.05 * torch.randn(B, 3, N, generator=g)
    y = torch.randint(0, 40, (B,), generator=g)
    utils, src = yanx27_module("pointnet2_utils")
    model, _ = yanx27_module("pointnet2_cls_" + a.impl)
    net = model.get_model(40, normal_channel=False)
    tm = Timers()
    tm.wrap(utils, "farthest_point_sample")
    tm.wrap(utils, "query_ball_point")
    opt = torch.optim.Adam(net.parameters(), lr=1e-3, betas=(0.9, 0.999), eps=1e-8, weight_decay=1e-4)
    if a.mode == "train":
        net.train()

        def fn():
            opt.zero_grad()
            F.nll_loss(net(pts)[0], y).backward()
            opt.step()
    else:
        net.eval()

        def fn():
            with torch.no_grad():
                net(pts)
    fn()
    warmup = 1
    tm.on = True
    r = timeit(fn, reps=a.reps, warmup=warmup)
    tm.on = False
    nrun = a.reps + warmup
    res = {"workload": "pointnet2_%s_cls" % a.impl, "impl": "yanx27 PointNet++ %s" % a.impl.upper(),
           "ref_commit": ref_commit(src), "mode": a.mode, "threads": a.threads, "batch": B, "points": N,
           "n_params": sum(p.numel() for p in net.parameters())}
    res.update(r)
    res["throughput"] = "%.1f clouds/s" % (1e3 * B / r["median_ms"])
    for name, key in (("farthest_point_sample", "fps"), ("query_ball_point", "ball_query")):
        per_call_ms = 1e3 * tm.t.get(name, 0.0) / nrun
        res[key + "_ms_per_step"] = round(per_call_ms, 2)
        res[key + "_share_pct"] = round(100 * per_call_ms / r["median_ms"], 1)
    emit(res)


if __name__ == "__main__":
    main()
