"""scripts/sweep: reloc-eval's tables, then the plotting script's figure on its folder (reloc-eval
itself runs no interpreter). Also: reloc-eval's exit codes (2 for bad input), and its dump of
every hypothesis at chosen viewpoints (--hypotheses-at) beside the truth."""

import csv
import subprocess
import unittest

from harness import BIN_DIR, MRCLAM_DATASET6, SOURCE_DIR, PipelineTestCase

SWEEP = SOURCE_DIR / "scripts" / "sweep"


class SweepTest(PipelineTestCase):

    def test_the_sweep_writes_its_tables_and_the_figure(self):
        out = self.tmp / "sweep"
        env = {"RELOC_BUILD_DIR": str(BIN_DIR.parent), "PATH": "/usr/bin:/bin"}
        done = subprocess.run([str(SWEEP), "--ratios", "0.5", "--seeds", "1", "--schemes",
                               "hybrid", "--jobs", "1", "--out", str(out)],
                              capture_output=True, text=True, timeout=120, env=env)
        self.assertEqual(done.returncode, 0, done.stdout + done.stderr)
        for name in ("results.csv", "summary.md", "performance.png"):
            self.assertTrue((out / name).stat().st_size > 0, name)
        self.assertIn("the figure: tools/plots/plot_sweep.py", done.stderr)

    def test_every_hypothesis_at_the_chosen_viewpoints_beside_the_truth(self):
        out = self.tmp / "hypotheses"
        code, text = self.run_tool("reloc-eval", "--ratios", "0.3", "--seeds", "1", "--schemes",
                                   "hybrid,exhaustive", "--jobs", "1", "--hypotheses-at",
                                   "100,400", "--out", out)
        self.assertEqual(code, 0, text)
        with open(out / "hypotheses.csv") as f:
            rows = list(csv.DictReader(f))
        with open(out / "results.csv") as f:
            results = {r["scheme"]: r for r in csv.DictReader(f)}
        for scheme in ("hybrid", "exhaustive"):
            for seq in ("100", "400"):
                mine = [r for r in rows if r["scheme"] == scheme and r["seq"] == seq]
                self.assertGreater(len(mine), 100, (scheme, seq))
                self.assertEqual([int(r["hypothesis"]) for r in mine], list(range(len(mine))))
                self.assertEqual(sum(int(r["chosen"]) for r in mine), 1, (scheme, seq))
            # The last viewpoint's chosen hypothesis is the estimate the run ends with.
            chosen = [r for r in rows if r["scheme"] == scheme and r["seq"] == "400"
                      and r["chosen"] == "1"][0]
            self.assertLess(float(chosen["robot_error_m"]), 2.0)
            self.assertAlmostEqual(float(chosen["robot_error_m"]),
                                   float(results[scheme]["goal_error_raw_m"]), places=6)
            self.assertGreaterEqual(int(chosen["matched_refined_final"]), 3)
        code, text = self.run_tool("reloc-eval", "--ratios", "0.3", "--hypotheses-at", "100")
        self.assertEqual(code, 2, text)
        self.assertIn("--hypotheses-at needs --out", text)
        code, text = self.run_tool("reloc-eval", "--ratios", "0.3", "--hypotheses-at", "1e2",
                                   "--out", out)
        self.assertEqual(code, 2, text)
        self.assertIn("'1e2' is not a viewpoint seq", text)

    @unittest.skipUnless((MRCLAM_DATASET6 / "Barcodes.dat").exists(),
                         f"no MR.CLAM Dataset 6 at {MRCLAM_DATASET6}")
    def test_the_mover_ablations_on_a_real_robot(self):
        # Robot 3's first 300 s: the other robots pass by. movers-hidden gives the relocator
        # fewer features than the pipeline; movers-pose-free changes SEIF, so the estimates.
        results = {}
        for oracle in ("none", "movers-hidden", "movers-pose-free"):
            out = self.tmp / oracle
            code, text = self.run_tool(
                "reloc-eval", "--scenario", SOURCE_DIR / "scenarios" / "mrclam6-robot1.textproto",
                "--set", "dataset.robot=3", "--set", "dataset.duration_s=300", "--ratios", "0",
                "--seeds", "1", "--schemes", "hybrid", "--jobs", "1", "--oracle", oracle,
                "--out", out)
            self.assertEqual(code, 0, text)
            with open(out / "results.csv") as f:
                results[oracle] = list(csv.DictReader(f))[0]
        pipeline, hidden, pose_free = (results[o] for o in ("none", "movers-hidden",
                                                            "movers-pose-free"))
        self.assertLess(int(hidden["features_final"]), int(pipeline["features_final"]))
        self.assertNotEqual(pose_free["goal_error_raw_m"], pipeline["goal_error_raw_m"])

    def test_bad_input_exits_2(self):
        code, text = self.run_tool("reloc-eval", "--ratios", "0.5", "--schemes", "nonesuch")
        self.assertEqual(code, 2, text)
        self.assertIn("unknown scheme 'nonesuch'", text)
        code, text = self.run_tool("reloc-eval", "--set", "relocator.nope=1")
        self.assertEqual(code, 2, text)


if __name__ == "__main__":
    unittest.main()
