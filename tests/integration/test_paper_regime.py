"""The paper's finding on order rules, pinned on one environment of its regime
(scenarios/paper-loose.textproto, change 0.45, seed 1): the hybrid relocates, depth-first and
breadth-first do not (services/evaluator/README.md, "The paper's regime")."""

import csv
import unittest

from harness import SOURCE_DIR, PipelineTestCase


class PaperRegimeTest(PipelineTestCase):

    def test_at_045_only_the_hybrid_relocates(self):
        out = self.tmp / "loose"
        code, text = self.run_tool(
            "reloc-eval", "--scenario", SOURCE_DIR / "scenarios" / "paper-loose.textproto",
            "--ratios", "0.45", "--seeds", "1", "--jobs", "1", "--out", out, timeout_s=200)
        self.assertEqual(code, 0, text)
        with open(out / "results.csv") as f:
            goal = {r["scheme"]: float(r["goal_error_m"]) for r in csv.DictReader(f)}
        self.assertLess(goal["hybrid"], 2.0, goal)
        self.assertGreater(goal["depth-first"], 2.0, goal)
        self.assertGreater(goal["breadth-first"], 2.0, goal)


if __name__ == "__main__":
    unittest.main()
