"""Tests of the side-by-side tooling and of train_points_ref.py's metrics (no torch needed; the
metric tests need numpy, so run them with the bench venv's python):
  /work/venv/bin/python -m unittest discover -s bench/peer -p 'test_*.py'
"""
import io
import json
import os
import subprocess
import sys
import tempfile
import unittest
from contextlib import redirect_stdout

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import bench_results  # noqa: E402
import meshcnn_table  # noqa: E402
import points_table  # noqa: E402


def gbench(name, ms, noise=0.0, **extra):
    return {"benchmarks": [dict({"name": name + "/min_time:0.500/real_time", "run_type": "iteration",
                                 "real_time": ms * 1e3, "time_unit": "us", "other_cores": noise}, **extra)]}


class BenchResultsTest(unittest.TestCase):
    def test_median_aggregate_stands_for_repetitions(self):
        data = {"benchmarks": [
            {"name": "BM_a/real_time", "run_name": "BM_a/real_time", "run_type": "aggregate",
             "aggregate_name": "mean", "real_time": 9.0, "time_unit": "ms"},
            {"name": "BM_a/real_time", "run_name": "BM_a/real_time", "run_type": "aggregate",
             "aggregate_name": "median", "real_time": 2.0, "time_unit": "ms"},
            {"name": "BM_b/4/min_time:0.500", "run_type": "iteration", "real_time": 1500.0, "time_unit": "ns"}]}
        e = bench_results.gbench_entries(data)
        self.assertEqual(sorted(e), ["BM_a", "BM_b/4"])
        self.assertEqual(bench_results.gbench_ms(e["BM_a"]), 2.0)
        self.assertAlmostEqual(bench_results.gbench_ms(e["BM_b/4"]), 1.5e-3)

    def test_fmt(self):
        self.assertEqual(bench_results.fmt(None), "-")
        self.assertEqual(bench_results.fmt(12.345), "12.3")
        self.assertEqual(bench_results.fmt(12345.6), "12346")


class MeshcnnTableTest(unittest.TestCase):
    def write(self, suffix, text):
        f = tempfile.NamedTemporaryFile("w", suffix=suffix, delete=False)
        self.addCleanup(os.unlink, f.name)
        f.write(text)
        f.close()
        return f.name

    def test_fp32_and_bf16_columns_against_the_jemalloc_reference(self):
        ref = self.write(".jsonl", "\n".join(json.dumps(r) for r in [
            {"alloc": "default", "mode": "train", "workload": "meshcnn_cls", "median_ms": 1500.0},
            {"alloc": "jemalloc", "mode": "train", "workload": "meshcnn_cls", "median_ms": 1200.0}]) + "\n")
        fp32 = self.write(".json", json.dumps(gbench("BM_meshcnn_cls_train_step", 300.0, 0.01)))
        bf16 = self.write(".json", json.dumps(gbench("BM_meshcnn_cls_train_step", 100.0, 0.03)))
        lines = meshcnn_table.table(ref, fp32, bf16).splitlines()
        self.assertEqual(len({line.count("|") for line in lines}), 1, "every row has the header's columns")
        row = next(line for line in lines if line.startswith("| training step, cls"))
        self.assertEqual([c.strip() for c in row.split("|")[1:-1]],
                         ["training step, cls (750 edges, batch 16)", "1500", "1200", "300", "4.0x", "100", "12.0x",
                          "0.03"])
        self.assertNotIn("bf16", meshcnn_table.table(ref, fp32).splitlines()[0])


class PointsTableTest(unittest.TestCase):
    def records(self, lines):
        f = tempfile.NamedTemporaryFile("w", suffix=".jsonl", delete=False)
        self.addCleanup(os.unlink, f.name)
        for r in lines:
            f.write(json.dumps(r) + "\n")
        f.close()
        return f.name

    def peer(self, workload, impl, alloc, ms, rss=500.0, noise=0.0):
        return {"side": "peer", "workload": workload, "impl": impl, "alloc": alloc, "noise": noise,
                "peak_rss_mb": rss, "result": {"impl": impl + " (peer)", "median_ms": ms}}

    def geo(self, name, ms, rss=100.0, noise=0.0):
        return {"side": "geograd", "noise": noise, "peak_rss_mb": rss, "result": gbench(name, ms, noise)}

    def table(self, lines):
        old = sys.argv
        sys.argv = ["points_table.py", self.records(lines)]
        out = io.StringIO()
        try:
            with redirect_stdout(out):
                points_table.main()
        finally:
            sys.argv = old
        return out.getvalue()

    def test_names_join_their_workloads(self):
        g, _, left = points_table.load(self.records([
            self.geo("BM_dgcnn_cls_train_step", 1), self.geo("BM_dgcnn_cls_inference", 2),
            self.geo("BM_pointnet_cls_train_step/0", 3), self.geo("BM_pointnet_cls_train_step/2", 4),
            self.geo("BM_pointnet2_ssg_inference", 5), self.geo("BM_pointnet_cls_train_step/1", 6),
            self.geo("BM_edge_conv_fused", 7)]))
        self.assertEqual({k: v["ms"] for k, v in g.items()},
                         {"dgcnn_train": 1, "dgcnn_infer": 2, "pointnet_vanilla_train": 3, "pointnet_tnet_train": 4,
                          "pointnet2_ssg_infer": 5})
        self.assertEqual([e["name"] for e in left], ["BM_pointnet_cls_train_step/1", "BM_edge_conv_fused"])

    def test_speed_ups_memory_and_noise(self):
        out = self.table([
            self.geo("BM_dgcnn_cls_train_step", 100.0, rss=250.0, noise=0.05),
            self.peer("dgcnn_train", "ref", "default", 400.0, rss=1500.0),
            self.peer("dgcnn_train", "ref", "jemalloc", 300.0, rss=1700.0, noise=0.3),
            self.peer("dgcnn_train", "pyg", "default", 250.0),
            self.peer("dgcnn_train", "pyg", "jemalloc", 200.0)])
        rows = {ln.split(" | ")[2]: ln for ln in out.splitlines() if ln.startswith("| DGCNN cls training")}
        self.assertIn("| 100 | ref (peer) | 400 | 300 | 3.00x | 250 / 1500 / 1700 | 0.30 |", rows["ref (peer)"])
        self.assertIn("| 2.00x |", rows["pyg (peer)"])
        self.assertIn("geograd 2.00x the fastest peer (pyg (peer), jemalloc)", out)
        self.assertIn("| PointNet++ SSG cls inference (batch 16) | - | - | - | - | - |", out)


try:
    import numpy as np
except ImportError:
    np = None


@unittest.skipIf(np is None, "numpy missing: run with the bench venv's python")
class MetricsTest(unittest.TestCase):
    def test_cls_overall_and_mean_class_accuracy(self):
        import train_points_ref as t
        m = t.cls_metrics(np.array([0, 0, 1, 1]), np.array([0, 1, 1, 1]), 2)
        self.assertAlmostEqual(m["test_oa"], 0.75)
        self.assertAlmostEqual(m["test_mean_class_acc"], (1 + 2 / 3) / 2)

    def test_seg_miou_counts_absent_parts_as_one(self):
        import train_points_ref as t
        pred = np.array([[0, 0, 1, 1], [2, 2, 2, 2]])
        truth = np.array([[0, 1, 1, 1], [2, 2, 2, 2]])
        m = t.seg_metrics(pred, truth, 3)
        self.assertAlmostEqual(m["test_acc"], 7 / 8)
        self.assertAlmostEqual(m["test_miou"], ((1 / 2 + 2 / 3 + 1) / 3 + 1) / 2)


class GuardedTest(unittest.TestCase):
    def run_guarded(self, code, *args):
        rec = tempfile.NamedTemporaryFile(suffix=".jsonl", delete=False).name
        self.addCleanup(os.unlink, rec)
        p = subprocess.run([sys.executable, os.path.join(HERE, "guarded.py"), "--record", rec, "--tag", "side=peer",
                            "--no-wait", *args, "--", sys.executable, "-c", code], capture_output=True, text=True)
        with open(rec) as f:
            return p, [json.loads(ln) for ln in f]

    def test_noisy_runs_are_repeated_and_the_quietest_kept(self):
        code = "import json; print('log'); print(json.dumps({'other_cores': 0.9, 'median_ms': 1}))"
        p, recs = self.run_guarded(code, "--tries", "3", "--max-noise", "0.5")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(len(recs), 1)
        self.assertEqual((recs[0]["attempts"], recs[0]["noise"], recs[0]["side"]), (3, 0.9, "peer"))
        self.assertGreater(recs[0]["peak_rss_mb"], 1.0)
        self.assertEqual(recs[0]["result"]["median_ms"], 1)

    def test_quiet_run_is_kept_at_once(self):
        p, recs = self.run_guarded("print('{\"other_cores\": 0.1}')", "--tries", "3")
        self.assertEqual(recs[0]["attempts"], 1)

    def test_failure_is_reported_and_nothing_recorded(self):
        p, recs = self.run_guarded("import sys; sys.exit(3)")
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("exited with 3", p.stderr)
        self.assertEqual(recs, [])


if __name__ == "__main__":
    unittest.main()
