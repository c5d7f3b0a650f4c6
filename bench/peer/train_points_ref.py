"""Trains a point-model reference implementation (PyTorch) on a dataset file written by
`geograd sample`, so its accuracy can be compared with geograd's on exactly the same points.

usage: python train_points_ref.py --model MODEL --data FILE.safetensors
           [--epochs 250] [--batch B] [--test-batch B] [--points N] [--threads 2] [--seed 1]
           [--checkpoint STATE.pt [--stop-after E]]

--checkpoint: the whole training state (weights, optimiser, RNGs, the epochs so far) is written
there after every epoch (temp file + rename), and a run started with an existing file continues
after its last epoch: the schedule, the random draws and so the result are those of one
uninterrupted run. Only the new epochs' lines are printed; the summary covers all of them.
--stop-after E ends the run after epoch E of the schedule (then continue with --checkpoint), as
geograd train --stop-after does.

MODEL and the recipe each follows (the reference code is imported, never copied: export
it with bench/peer/setup_point_refs.sh, which sets DGCNN_SRC / POINTNET_SRC / POINTNET2_SRC):
  dgcnn          WangYueFt/dgcnn pytorch/model.py DGCNN (k 20, emb 1024, dropout 0.5), as its
                 main.py: SGD lr 0.1 momentum 0.9 wd 1e-4, CosineAnnealingLR(epochs, eta_min 1e-3),
                 util.cal_loss (label smoothing 0.2), data.translate_pointcloud (per-axis scale
                 U[2/3, 3/2] + shift U[-0.2, 0.2]) then shuffle the points; batch 32, test batch 16.
  pointnet       fxia22/pointnet.pytorch PointNetCls(feature_transform=False): input T-Net only;
  pointnet_ft    ... feature_transform=True: loss + 0.001 * feature_transform_regularizer.
                 Both: NLL loss, Adam 1e-3, lr x0.7 every 20 epochs floored at 1e-5 (the TF
                 original's x0.7 per 200k samples; fxia22's own script uses x0.5), rotation about
                 y + jitter N(0, 0.01) clipped 0.05 (provider.rotate_point_cloud / jitter_point_cloud
                 of yanx27, which follow the TF original; fxia22 jitters N(0, 0.02) unclipped); batch 32.
  pointnet2_ssg  yanx27/Pointnet_Pointnet2_pytorch pointnet2_cls_ssg / pointnet2_cls_msg get_model
  pointnet2_msg  (xyz only), as its train_classification.py: NLL loss, Adam 1e-3 wd 1e-4,
                 StepLR(20, 0.7), provider.random_scale_point_cloud + shift_point_cloud
                 (--point-dropout adds its random_point_dropout; --jitter adds jitter_point_cloud,
                 N(0, 0.01) clipped 0.05, as geograd's pointnet2 cls presets do); batch 24.
  pointnet_seg   segmentation: fxia22 PointNetDenseCls(feature_transform=True), as its
                 train_segmentation.py (NLL per point + 0.001 * regulariser, Adam 1e-3, lr x0.5 every
                 20 epochs, here floored at 1e-5 like the TF part_seg script); augmentation and batch
                 as pointnet above.
  pointnet2_seg  segmentation: yanx27 pointnet2_part_seg_ssg get_model (xyz only), as its
                 train_partseg.py: Xavier-normal init of Conv2d / Linear, NLL per point, Adam 1e-3 wd 1e-4,
                 lr 1e-3 * 0.5^(epoch // 20) floored at 1e-5 and BN momentum 0.1 * 0.5^(epoch // 20)
                 floored at 0.01, scale + shift; batch 16. Its 16-way category one-hot is always
                 category 0 (our segmentation files hold one kind of object).
Common: the cls schedulers step at the start of every epoch (the idiom all three use, so epoch
e trains with the rate the schedule gives step e + 1); the last incomplete training batch is
dropped (BatchNorm cannot take a batch of one); test batches run in eval mode, in file order.
Mean-class accuracy is the mean over the classes present in the test split of the per-class
recall (DGCNN's balanced_accuracy_score).

Dataset file (models/pointcloud/sample_export.h): points (S, N, 3) float32, labels (S,) (task cls)
or (S, N) (task seg) int32 or int64, split (S,) int32 (0 train, 1 test), metadata task and
classes (JSON list of class or part names; also read as class_names).

stdout: one JSON line per epoch (epoch, lr, loss, train_acc, then cls: test_oa,
test_mean_class_acc; seg: test_acc (per point), test_miou (per cloud the mean over all part
labels of their IoU, 1 for a part in neither prediction nor truth, averaged over clouds); seconds,
train_seconds), then a summary line ("summary": true, best and final values).
"""
import argparse
import json
import os
import random
import sys
import time
import warnings

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from point_recipes import RECIPES  # noqa: E402
from point_refs import ref_commit  # noqa: E402

def load_dataset(path, points):
    import numpy as np
    from safetensors import safe_open
    from safetensors.numpy import load_file
    if not os.path.isfile(path):
        raise SystemExit("train_points_ref: %s: no such dataset file (write one with `geograd sample`)" % path)
    t = load_file(path)
    with safe_open(path, "np") as f:
        meta = f.metadata() or {}
    for key in ("points", "labels", "split"):
        if key not in t:
            raise SystemExit("train_points_ref: %s: no tensor %r (has %s)" % (path, key, sorted(t)))
    pts, labels, split = t["points"].astype(np.float32), t["labels"].astype(np.int64), t["split"]
    if pts.ndim != 3 or pts.shape[2] != 3:
        raise SystemExit("train_points_ref: %s: points must be (S, N, 3), got %s" % (path, pts.shape))
    task = meta.get("task", "cls" if labels.ndim == 1 else "seg")
    want = pts.shape[:1] if task == "cls" else pts.shape[:2]
    if task not in ("cls", "seg") or labels.shape != want:
        raise SystemExit("train_points_ref: %s: task %r needs labels of shape %s, got %s"
                         % (path, task, want, labels.shape))
    names = meta.get("classes", meta.get("class_names"))
    num_classes = len(json.loads(names)) if names else int(labels.max()) + 1
    if labels.min() < 0 or labels.max() >= num_classes:
        raise SystemExit("train_points_ref: %s: labels outside [0, %d)" % (path, num_classes))
    if points:
        if points > pts.shape[1]:
            raise SystemExit("train_points_ref: --points %d but the file has %d per cloud" % (points, pts.shape[1]))
        pts = pts[:, :points]  # the first points, as DGCNN's loader does
        labels = labels if task == "cls" else labels[:, :points]
    train, test = split == 0, split == 1
    return task, pts[train], labels[train], pts[test], labels[test], num_classes


def cls_metrics(pred, y, num_classes):
    import numpy as np
    recall = [np.mean(pred[y == c] == c) for c in np.unique(y)]
    return {"test_oa": float(np.mean(pred == y)), "test_mean_class_acc": float(np.mean(recall))}


def seg_metrics(pred, y, num_classes):
    import numpy as np
    ious = []
    for p, t in zip(pred, y):
        inter = np.array([np.sum((p == c) & (t == c)) for c in range(num_classes)])
        union = np.array([np.sum((p == c) | (t == c)) for c in range(num_classes)])
        ious.append(np.mean(np.where(union == 0, 1.0, inter / np.maximum(union, 1))))
    return {"test_acc": float(np.mean(pred == y)), "test_miou": float(np.mean(ious))}


METRICS = {"cls": (cls_metrics, "test_oa", "test_mean_class_acc"), "seg": (seg_metrics, "test_miou", "test_acc")}


def evaluate(rec, x, y, batch, num_classes):
    import numpy as np
    import torch
    rec.net.eval()
    pred = []
    with torch.no_grad():
        for i in range(0, len(x), batch):
            scores, _ = rec.forward(torch.from_numpy(x[i:i + batch]).transpose(2, 1).contiguous())
            pred.append(scores.argmax(-1).numpy())
    return METRICS[rec.task][0](np.concatenate(pred), y, num_classes)


def train_epoch(rec, x, y, batch):
    """mean loss and accuracy (per cloud or per point) over the epoch's augmented batches"""
    import numpy as np
    import torch
    rec.net.train()
    order = np.random.permutation(len(x))
    loss_sum, correct, seen, batches = 0.0, 0, 0, 0
    for i in range(0, len(x) - batch + 1, batch):
        idx = order[i:i + batch]
        pts = torch.from_numpy(np.ascontiguousarray(rec.augment(x[idx].copy()), dtype=np.float32))
        target = torch.from_numpy(y[idx])
        rec.opt.zero_grad()
        scores, loss_of = rec.forward(pts.transpose(2, 1).contiguous())
        loss = loss_of(target)
        loss.backward()
        rec.opt.step()
        loss_sum += loss.item()
        batches += 1
        correct += int((scores.argmax(-1) == target).sum())
        seen += target.numel()
    return loss_sum / batches, correct / seen


def save_state(path, rec, history, config):
    import numpy as np
    import torch
    state = {"net": rec.net.state_dict(), "opt": rec.opt.state_dict(), "history": history, "config": config,
             "rng": (random.getstate(), np.random.get_state(), torch.get_rng_state())}
    torch.save(state, path + ".tmp")
    os.replace(path + ".tmp", path)


def load_state(path, rec, config):
    """the epochs done so far; rec continues after them"""
    import numpy as np
    import torch
    try:
        state = torch.load(path, weights_only=False)
        if state["config"] != config:
            raise SystemExit("train_points_ref: %s was written with other settings: %s" % (path, state["config"]))
        history = state["history"]
        for epoch in range(len(history)):  # replay the schedule; the optimiser state then overrides its lr
            rec.start_epoch(epoch)
        rec.net.load_state_dict(state["net"])
        rec.opt.load_state_dict(state["opt"])
    except (OSError, RuntimeError, KeyError, ValueError, EOFError) as e:  # truncated, not ours, ...
        raise SystemExit("train_points_ref: %s: cannot resume from it (%s)" % (path, e))
    py, npy, th = state["rng"]
    random.setstate(py)
    np.random.set_state(npy)
    torch.set_rng_state(th)
    return history


def emit(d):
    sys.stdout.write(json.dumps(d) + "\n")
    sys.stdout.flush()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--model", choices=sorted(RECIPES), required=True)
    ap.add_argument("--data", required=True)
    ap.add_argument("--epochs", type=int, default=250)
    ap.add_argument("--batch", type=int, help="training batch (default: the recipe's)")
    ap.add_argument("--test-batch", type=int, help="test batch (default: the recipe's)")
    ap.add_argument("--points", type=int, help="use the first N points of each cloud (default: all)")
    ap.add_argument("--k", type=int, default=20, help="DGCNN neighbours")
    ap.add_argument("--point-dropout", action="store_true", help="PointNet++ cls: yanx27's random point dropout")
    ap.add_argument("--jitter", action="store_true", help="PointNet++ cls: also jitter N(0, 0.01) clipped 0.05")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--checkpoint", help="save the training state here every epoch; resume from it if it exists")
    ap.add_argument("--stop-after", type=int, help="end after this epoch of the schedule (needs --checkpoint)")
    a = ap.parse_args()
    if a.stop_after is not None and not a.checkpoint:
        ap.error("--stop-after needs --checkpoint (to continue from)")
    if a.epochs < 1:
        ap.error("--epochs must be at least 1")
    for k in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
        os.environ[k] = str(a.threads)
    warnings.filterwarnings("ignore")  # the schedulers' "step() before optimizer.step()" notice
    from common import log, setup_threads
    setup_threads(a.threads)
    import numpy as np
    import torch
    random.seed(a.seed)
    np.random.seed(a.seed)
    torch.manual_seed(a.seed)

    task, xtr, ytr, xte, yte, num_classes = load_dataset(a.data, a.points)
    rec = RECIPES[a.model](a, num_classes)
    if rec.task != task:
        raise SystemExit("train_points_ref: %s is a %s model but %s holds a %s dataset" % (a.model, rec.task, a.data,
                                                                                          task))
    batch, test_batch = a.batch or rec.batch, a.test_batch or rec.test_batch
    if len(xtr) < batch:
        raise SystemExit("train_points_ref: the train split has %d clouds, fewer than the batch (%d)"
                         % (len(xtr), batch))
    if len(xte) == 0:
        raise SystemExit("train_points_ref: %s has no test clouds (split == 1)" % a.data)
    log("%s: %d train / %d test clouds of %d points, %d classes, batch %d" % (
        rec.impl, len(xtr), len(xte), xtr.shape[1], num_classes, batch))

    _, key, other = METRICS[task]
    history, t_start = [], time.perf_counter()
    config = {k: v for k, v in vars(a).items() if k not in ("threads", "checkpoint", "stop_after")}
    config["data"] = os.path.realpath(a.data)
    if a.checkpoint and os.path.isfile(a.checkpoint):
        history = load_state(a.checkpoint, rec, config)
        log("resuming after epoch %d of %d from %s" % (len(history), a.epochs, a.checkpoint))
    for epoch in range(len(history), min(a.epochs, a.stop_after or a.epochs)):
        rec.start_epoch(epoch)
        lr = rec.opt.param_groups[0]["lr"]
        t0 = time.perf_counter()
        loss, train_acc = train_epoch(rec, xtr, ytr, batch)
        t1 = time.perf_counter()
        row = {"epoch": epoch, "lr": lr, "loss": round(loss, 6), "train_acc": round(train_acc, 6)}
        row.update({k: round(v, 6) for k, v in evaluate(rec, xte, yte, test_batch, num_classes).items()})
        row.update(seconds=round(time.perf_counter() - t0, 3), train_seconds=round(t1 - t0, 3))
        history.append(row)
        emit(row)
        if a.checkpoint:
            save_state(a.checkpoint, rec, history, config)

    if len(history) < a.epochs:
        log("stopped after epoch %d of %d; continue with --checkpoint %s" % (len(history), a.epochs, a.checkpoint))
        return
    best = max(history, key=lambda r: (r[key], -r["epoch"]))
    emit({"summary": True, "model": a.model, "impl": rec.impl, "ref_commit": ref_commit(rec.ref),
          "torch": torch.__version__, "data": os.path.abspath(a.data), "task": task, "classes": num_classes,
          "train_clouds": len(xtr), "test_clouds": len(xte), "points": int(xtr.shape[1]), "epochs": a.epochs,
          "batch": batch, "threads": a.threads, "seed": a.seed,
          "n_params": sum(p.numel() for p in rec.net.parameters()),
          "best_" + key: best[key], "best_epoch": best["epoch"], "best_epoch_" + other[5:]: best[other],
          "best_" + other: max(r[other] for r in history),
          "final_" + key: history[-1][key], "final_" + other: history[-1][other],
          "total_seconds": round(time.perf_counter() - t_start, 1)})


if __name__ == "__main__":
    main()
