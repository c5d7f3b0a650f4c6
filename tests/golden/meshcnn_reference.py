"""MeshCNN's layers in plain PyTorch/numpy, written from the study of the
reference's models/layers code, in the reference's own style:
a dense E x E union matrix, a heapq priority queue, Python lists for the
vertex -> edge lists (with the reference's stale entries), vertex renaming by a
sweep over the whole edge array. It is deliberately a different implementation
from geograd's (CSR groups, incremental occurrences, union-find renaming), so
agreement between the two means something. Used by make_meshcnn_goldens.py and
bench/peer/bench_meshcnn_layers_ref.py.

Layout here is the reference's: features (B, C, E), channels first.
"""
import heapq

import numpy as np
import torch
import torch.nn.functional as F


# --- mesh_prepare: OBJ -> edges, gemm, sides (§1) ---------------------------------

def read_obj(path):
    vs, faces = [], []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "v":
                vs.append([float(p) for p in parts[1:4]])
            elif parts[0] == "f":
                idx = [int(p.split("/")[0]) for p in parts[1:]]
                assert len(idx) == 3, f"{path}: not a triangle"
                faces.append([i - 1 if i > 0 else len(vs) + i for i in idx])
    return np.array(vs), np.array(faces, dtype=np.int64)


def edge_table(faces, n_vertices):
    """Edges by first appearance over the faces (sorted keys), gemm slots 0, 1 =
    next and next-next edge of the first face, 2, 3 those of the second face."""
    seen_half_edges = set()
    for f in faces:
        for i in range(3):
            h = (f[i], f[(i + 1) % 3])
            assert h not in seen_half_edges, "this script expects meshes that need no face removal"
            seen_half_edges.add(h)
    ids, edges, gemm, filled = {}, [], [], []
    for f in faces:
        fe = []
        for i in range(3):
            key = tuple(sorted((int(f[i]), int(f[(i + 1) % 3]))))
            if key not in ids:
                ids[key] = len(edges)
                edges.append(list(key))
                gemm.append([-1, -1, -1, -1])
                filled.append(0)
            fe.append(ids[key])
        for i in range(3):
            e = fe[i]
            gemm[e][filled[e]] = fe[(i + 1) % 3]
            gemm[e][filled[e] + 1] = fe[(i + 2) % 3]
            filled[e] += 2
    gemm = np.array(gemm, dtype=np.int64)
    sides = np.full_like(gemm, -1)
    for e in range(len(edges)):
        for k in range(4):
            n = gemm[e, k]
            if n >= 0:
                sides[e, k] = list(gemm[n]).index(e)
    ve = [[] for _ in range(n_vertices)]
    for e, (u, v) in enumerate(edges):
        ve[u].append(e)
        ve[v].append(e)
    return np.array(edges, dtype=np.int64), gemm, sides, ve


class RefMesh:
    def __init__(self, path):
        self.path = path
        vs, faces = read_obj(path)
        self.edges, self.gemm, self.sides, self.ve = edge_table(faces, len(vs))
        self.count = len(self.edges)
        self.history = []  # per pool: (groups, occurrences, finer gemm)
        self.stats = {"collapses": 0, "triplets": 0}


# --- MeshConv (§2) -------------------------------------------------------------------

def mesh_conv(x, gemms, weight, bias):
    """x: (B, C, E); gemms: list of (E_b, 4) tables; weight: Conv2d (O, C, 1, 5).
    The index [e, a, b, c, d] is shifted by one over a zero column, so -1 reads
    zeros; rows past a mesh's edges index 0, i.e. edge 0 (the reference's quirk)."""
    B, C, E = x.shape
    idx = torch.zeros(B, E, 5, dtype=torch.long)
    for b, g in enumerate(gemms):
        n = len(g)
        idx[b, :n, 0] = torch.arange(n) + 1
        idx[b, :n, 1:] = torch.from_numpy(g) + 1
    xp = torch.cat([torch.zeros(B, C, 1, dtype=x.dtype), x], dim=2)
    f = torch.stack([xp[b][:, idx[b]] for b in range(B)])  # (B, C, E, 5)
    a, bb, c, d = f[..., 1], f[..., 2], f[..., 3], f[..., 4]
    sym = torch.stack([f[..., 0], a + c, bb + d, (a - c).abs(), (bb - d).abs()], dim=3)
    return F.conv2d(sym, weight, bias).squeeze(-1)  # (B, O, E)


# --- MeshPool (§3) -------------------------------------------------------------------

def _relink(m, e1, s1, e2, s2):
    m.gemm[e1, s1], m.gemm[e2, s2] = e2, e1
    m.sides[e1, s1], m.sides[e2, s2] = s2, s1


def _face(m, e, s):
    a, b = m.gemm[e, s], m.gemm[e, s + 1]
    sa, sb = m.sides[e, s], m.sides[e, s + 1]
    oa, ob = (sa - sa % 2 + 2) % 4, (sb - sb % 2 + 2) % 4
    return a, b, sa, sb, oa, ob, [m.gemm[a, oa], m.gemm[a, oa + 1]], [m.gemm[b, ob], m.gemm[b, ob + 1]]


def _near_boundary(m, e):
    return any(n == -1 or (m.gemm[n] == -1).any() for n in m.gemm[e])


def _drop_from_ve(m, e):
    for v in m.edges[e]:
        m.ve[v].remove(e)


class _Level:
    def __init__(self, m, target):
        self.m, self.target = m, target
        n = m.count
        self.G = torch.eye(n, dtype=torch.float64)
        self.alive = np.ones(n, dtype=bool)

    def unite(self, src, dst):
        self.G[dst] += self.G[src]

    def valence3(self, e, s):
        """Finds a valence-3 apex beside e on side s; re-links and unites, returns its 3 edges."""
        m = self.m
        a, b, sa, sb, oa, ob, out_a, out_b = _face(m, e, s)
        hits = [(i, j) for i in range(2) for j in range(2) if out_a[i] == out_b[j]]
        if not hits:
            return None
        assert len(hits) == 1
        i, j = hits[0]
        mid, ua, ub = out_a[i], out_a[1 - i], out_b[1 - j]
        usa, usb = m.sides[a, oa + 1 - i], m.sides[b, ob + 1 - j]
        _relink(m, e, s, ua, usa)
        _relink(m, e, s + 1, ub, usb)
        _relink(m, ua, usa ^ 1, ub, usb ^ 1)
        for src, dst in ((a, e), (b, e), (a, ua), (mid, ua), (b, ub), (mid, ub)):
            self.unite(src, dst)
        return [a, b, mid]

    def remove_triplet(self, t):
        m = self.m
        common = set(m.edges[t[0]])
        for x in t:
            common &= set(m.edges[x])
            self.alive[x] = False
        assert len(common) == 1
        m.count -= 3  # the three edges stay in the ve lists (the reference's quirk)
        m.stats["triplets"] += 1

    def clean_side(self, e, s):
        m = self.m
        if m.count <= self.target:
            return False
        t = self.valence3(e, s)
        while t is not None and m.count > self.target:
            self.remove_triplet(t)
            if m.count <= self.target or _near_boundary(m, e):
                return False
            t = self.valence3(e, s)
        return True

    def link_ok(self, e):
        m = self.m
        va, vb = m.edges[e]
        ring_a = set(m.edges[m.ve[va]].reshape(-1).tolist())
        ring_b = set(m.edges[m.ve[vb]].reshape(-1).tolist())
        return len((ring_a & ring_b) - {va, vb}) == 2

    def fold(self, e, s):
        m = self.m
        a, b, sa, sb, oa, ob, out_a, out_b = _face(m, e, s)
        base = sa - sa % 2
        _relink(m, a, base, out_b[0], m.sides[b, ob])
        _relink(m, a, base + 1, out_b[1], m.sides[b, ob + 1])
        self.unite(b, a)
        self.unite(e, a)
        self.alive[b] = False
        _drop_from_ve(m, b)
        m.count -= 1

    def try_edge(self, e):
        if _near_boundary(self.m, e):
            return
        if not (self.clean_side(e, 0) and self.clean_side(e, 2) and self.link_ok(e)):
            return
        m = self.m
        self.fold(e, 0)
        self.fold(e, 2)
        _drop_from_ve(m, e)
        va, vb = m.edges[e]
        m.ve[va].extend(m.ve[vb])
        m.edges[m.edges == vb] = va
        self.alive[e] = False
        m.count -= 1
        m.stats["collapses"] += 1

    def compact(self):
        m, alive = self.m, self.alive
        n_old = len(alive)
        new_index = np.zeros(n_old + 1, dtype=np.int64)
        new_index[-1] = -1
        new_index[:n_old][alive] = np.arange(alive.sum())
        finer_gemm = m.gemm.copy()
        m.gemm = new_index[m.gemm[alive]]
        m.edges = m.edges[alive]
        m.sides = m.sides[alive]
        m.ve = [[int(new_index[x]) for x in lst] for lst in m.ve]  # dead ids -> 0
        occurrences = self.G.sum(0)
        groups = self.G.clamp(0, 1)[torch.from_numpy(alive)]
        m.history.append((groups, occurrences, finer_gemm))
        return groups


def mesh_pool(x, meshes, target):
    """x: (B, C, E) -> (B, C, target); mutates the meshes, as the reference does."""
    out = []
    for b, m in enumerate(meshes):
        n = m.count
        fe = x[b, :, :n]
        keys = (fe.detach().double() ** 2).sum(0)
        heap = [(float(keys[e]), e) for e in range(n)]
        heapq.heapify(heap)
        level = _Level(m, target)
        while m.count > target:
            if not heap:
                raise RuntimeError(f"{m.path}: cannot pool to {target} edges")
            _, e = heapq.heappop(heap)
            if level.alive[e]:
                level.try_edge(e)
        groups = level.compact()
        pooled = fe @ groups.t().to(x.dtype) / groups.sum(1).to(x.dtype)
        out.append(F.pad(pooled, (0, target - pooled.shape[1])))
    return torch.stack(out)


# --- MeshUnpool (§4) -----------------------------------------------------------------

def mesh_unpool(x, meshes, rows):
    """x: (B, C, E') -> (B, C, rows); pops each mesh's last pool and restores its gemm."""
    B, C, E = x.shape
    out = []
    for b, m in enumerate(meshes):
        groups, occurrences, finer_gemm = m.history.pop()
        g = torch.zeros(E, rows, dtype=torch.float64)
        g[: groups.shape[0], : groups.shape[1]] = groups
        occ = torch.ones(rows, dtype=torch.float64)
        occ[: occurrences.shape[0]] = occurrences
        out.append(x[b] @ (g / occ).to(x.dtype))
        m.gemm = finer_gemm
        m.count = len(finer_gemm)
    return torch.stack(out)
