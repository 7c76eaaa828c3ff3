"""The paper's finding on order rules, pinned on five environments of its regime
(scenarios/paper-loose.textproto, change 0.45, seeds 1-5): the hybrid relocates in every one,
depth-first is unreliable (fails in most), breadth-first fails in every one
(services/evaluator/README.md, "The paper's regime"). One environment alone is a coin: a change
in the local map decides whether depth-first's one hypothesis there happens to be right."""

import csv
import unittest

from harness import SOURCE_DIR, PipelineTestCase


class PaperRegimeTest(PipelineTestCase):

    def test_at_045_only_the_hybrid_relocates(self):
        out = self.tmp / "loose"
        code, text = self.run_tool(
            "reloc-eval", "--scenario", SOURCE_DIR / "scenarios" / "paper-loose.textproto",
            "--ratios", "0.45", "--seeds", "1,2,3,4,5", "--jobs", "2", "--out", out,
            timeout_s=300)
        self.assertEqual(code, 0, text)
        successes = {"hybrid": 0, "depth-first": 0, "breadth-first": 0}
        with open(out / "results.csv") as f:
            rows = list(csv.DictReader(f))
        for r in rows:
            successes[r["scheme"]] += 1 if 0 <= float(r["goal_error_m"]) < 2.0 else 0
        self.assertEqual(len(rows), 15, text)
        self.assertEqual(successes["hybrid"], 5, successes)
        self.assertLessEqual(successes["depth-first"], 2, successes)
        self.assertEqual(successes["breadth-first"], 0, successes)


if __name__ == "__main__":
    unittest.main()
