"""The reference models and their training recipes, one function per reference: each builds
the network from the exported reference code (imported, never copied) and returns a Recipe.
Which script each recipe follows, and where it departs from it: train_points_ref.py's docstring.
"""
import os
import sys
import types

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from point_refs import yanx27_module  # noqa: E402  (also puts the shared peers on sys.path)


class Recipe(types.SimpleNamespace):
    """net; forward(x (B, 3, N)) -> (scores (B, C) or (B, N, C), loss(y)); opt; start_epoch(e), called
    before epoch e trains; augment(np (B, N, 3)) -> np; batch / test_batch defaults; task "cls" or
    "seg"; impl and ref (source dir) for the summary."""


def stepping(sched):
    """start_epoch for a torch scheduler stepped at the start of every epoch (the references' idiom)."""
    return lambda epoch: sched.step()


def dgcnn(a, num_classes):
    import numpy as np
    import torch
    from bench_dgcnn import load_ref  # patches the reference's hard-coded CUDA device
    mod, cal_loss = load_ref()
    try:
        import h5py  # noqa: F401  (data.py imports it for its ModelNet40 loader, unused here)
    except ImportError:
        sys.modules["h5py"] = types.ModuleType("h5py")
    import data as dgcnn_data  # reference pytorch/data.py
    net = mod.DGCNN(types.SimpleNamespace(k=a.k, emb_dims=1024, dropout=0.5), output_channels=num_classes)
    opt = torch.optim.SGD(net.parameters(), lr=0.1, momentum=0.9, weight_decay=1e-4)
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, a.epochs, eta_min=1e-3)

    def forward(x):
        logits = net(x)
        return logits, lambda y: cal_loss(logits, y)

    def augment(batch):
        out = []
        for pc in batch:
            pc = dgcnn_data.translate_pointcloud(pc)
            np.random.shuffle(pc)
            out.append(pc)
        return np.stack(out)
    return Recipe(net=net, forward=forward, opt=opt, start_epoch=stepping(sched), augment=augment, batch=32,
                  test_batch=16, task="cls",
                  impl="WangYueFt/dgcnn DGCNN (k=%d)" % a.k, ref=os.environ["DGCNN_SRC"])


def step_lr_floored(opt, every, gamma, floor):
    import torch
    base = opt.param_groups[0]["lr"]
    return torch.optim.lr_scheduler.LambdaLR(opt, lambda s: max(gamma ** (s // every), floor / base))


def pointnet(a, num_classes):
    import torch
    import torch.nn.functional as F
    from bench_pointnet import load
    m = load("POINTNET_SRC", "pointnet/model.py")
    provider, _ = yanx27_module("provider")
    ft = a.model == "pointnet_ft"
    net = m.PointNetCls(k=num_classes, feature_transform=ft)
    opt = torch.optim.Adam(net.parameters(), lr=1e-3, betas=(0.9, 0.999))

    def forward(x):
        logp, _, trans_feat = net(x)

        def loss(y):
            val = F.nll_loss(logp, y)
            return val + 0.001 * m.feature_transform_regularizer(trans_feat) if ft else val
        return logp, loss

    def augment(batch):
        return provider.jitter_point_cloud(provider.rotate_point_cloud(batch)).astype("float32")
    return Recipe(net=net, forward=forward, opt=opt, start_epoch=stepping(step_lr_floored(opt, 20, 0.7, 1e-5)),
                  augment=augment, batch=32, test_batch=32, task="cls", ref=os.environ["POINTNET_SRC"],
                  impl="fxia22 PointNetCls " + ("(3x3 + 64x64 T-Nets)" if ft else "(3x3 T-Net)"))


def pointnet2_cls(a, num_classes):
    import torch
    import torch.nn.functional as F
    provider, src = yanx27_module("provider")
    m, _ = yanx27_module("pointnet2_cls_" + a.model.split("_")[1])
    net = m.get_model(num_classes, normal_channel=False)
    opt = torch.optim.Adam(net.parameters(), lr=1e-3, betas=(0.9, 0.999), eps=1e-8, weight_decay=1e-4)

    def forward(x):
        logp, _ = net(x)
        return logp, lambda y: F.nll_loss(logp, y)

    def augment(batch):
        if a.point_dropout:
            batch = provider.random_point_dropout(batch)
        batch = provider.shift_point_cloud(provider.random_scale_point_cloud(batch))
        return provider.jitter_point_cloud(batch) if a.jitter else batch
    return Recipe(net=net, forward=forward, opt=opt, start_epoch=stepping(torch.optim.lr_scheduler.StepLR(opt, 20, 0.7)),
                  augment=augment, batch=24, test_batch=24, task="cls", ref=src,
                  impl="yanx27 PointNet++ %s cls" % a.model.split("_")[1].upper())


def pointnet2_seg(a, num_classes):
    import torch
    import torch.nn.functional as F
    provider, src = yanx27_module("provider")
    m, _ = yanx27_module("models.pointnet2_part_seg_ssg")
    net = m.get_model(num_classes, normal_channel=False)
    # train_partseg.py's weights_init: Xavier-normal weights and zero biases for Conv2d and Linear
    for mod in net.modules():
        if isinstance(mod, (torch.nn.Conv2d, torch.nn.Linear)):
            torch.nn.init.xavier_normal_(mod.weight)
            torch.nn.init.zeros_(mod.bias)
    opt = torch.optim.Adam(net.parameters(), lr=1e-3, betas=(0.9, 0.999), eps=1e-8, weight_decay=1e-4)

    def start_epoch(epoch):  # train_partseg.py: set directly from the epoch, no scheduler
        for group in opt.param_groups:
            group["lr"] = max(1e-3 * 0.5 ** (epoch // 20), 1e-5)
        for mod in net.modules():
            if isinstance(mod, (torch.nn.BatchNorm1d, torch.nn.BatchNorm2d)):
                mod.momentum = max(0.1 * 0.5 ** (epoch // 20), 0.01)

    def forward(x):
        # the network takes a one-hot of 16 ShapeNet categories; our files hold one object kind
        category = torch.zeros(x.shape[0], 16)
        category[:, 0] = 1
        logp, _ = net(x, category)
        return logp, lambda y: F.nll_loss(logp.reshape(-1, num_classes), y.reshape(-1))

    def augment(batch):
        return provider.shift_point_cloud(provider.random_scale_point_cloud(batch))
    return Recipe(net=net, forward=forward, opt=opt, start_epoch=start_epoch, augment=augment, batch=16,
                  test_batch=16, task="seg", ref=src, impl="yanx27 PointNet++ SSG part segmentation")


def pointnet_seg(a, num_classes):
    import torch
    import torch.nn.functional as F
    from bench_pointnet import load
    m = load("POINTNET_SRC", "pointnet/model.py")
    provider, _ = yanx27_module("provider")
    net = m.PointNetDenseCls(k=num_classes, feature_transform=True)
    opt = torch.optim.Adam(net.parameters(), lr=1e-3, betas=(0.9, 0.999))

    def forward(x):
        logp, _, trans_feat = net(x)
        return logp, lambda y: (F.nll_loss(logp.reshape(-1, num_classes), y.reshape(-1)) +
                                0.001 * m.feature_transform_regularizer(trans_feat))

    def augment(batch):
        return provider.jitter_point_cloud(provider.rotate_point_cloud(batch)).astype("float32")
    return Recipe(net=net, forward=forward, opt=opt, start_epoch=stepping(step_lr_floored(opt, 20, 0.5, 1e-5)),
                  augment=augment, batch=32, test_batch=32, task="seg", ref=os.environ["POINTNET_SRC"],
                  impl="fxia22 PointNetDenseCls (3x3 + 64x64 T-Nets)")


RECIPES = {"dgcnn": dgcnn, "pointnet": pointnet, "pointnet_ft": pointnet, "pointnet2_ssg": pointnet2_cls,
           "pointnet2_msg": pointnet2_cls, "pointnet_seg": pointnet_seg, "pointnet2_seg": pointnet2_seg}
