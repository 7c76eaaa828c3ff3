"""One system, two layouts: the same scenario and seed run as separate processes in lockstep
(simulator, detector, seif, three relocators, evaluator) and in one process (reloc-eval, the same
cores by function calls) give identical estimates for every scheme and every viewpoint."""

import csv
import unittest

from harness import PipelineTestCase

SCHEMES = ("hybrid", "depth-first", "breadth-first")
# Everything the relocators decide (timings excluded: they are measured, not computed).
COLUMNS = ("state", "valid", "x_m", "y_m", "theta_rad", "psi_x_m", "psi_y_m", "psi_theta_rad",
           "best_inliers", "best_scorings", "hypotheses", "features", "new_hypotheses",
           "pairs_scored", "group_sizes", "group_draws", "error_m", "true_x_m", "true_y_m")


def read(path):
    with open(path) as f:
        return {(r["scheme"], int(r["seq"])): r for r in csv.DictReader(f)}


class TwoLayoutsTest(PipelineTestCase):

    def test_multi_process_and_in_process_estimates_are_identical(self):
        # A change ratio other than the default's, through the command line of both layouts.
        ratio = "0.6"
        expect = []
        for name in ("landmark-detector", "seif", "evaluator", *SCHEMES):
            expect += ["--expect", name]
        self.start("sensor-simulator", "--change-ratio", ratio, *expect)
        self.start("landmark-detector", "--exit-when-done")
        self.start("seif", "--exit-when-done")
        for s in SCHEMES:
            self.start("ransac-relocator", "--scheme", s, "--exit-when-done", name=s)
        out = self.tmp / "multi"
        evaluator = self.start("evaluator", "--schemes", *SCHEMES, "--out", out,
                               "--timeout-s", "150")
        self.assertEqual(evaluator.wait(180), 0, evaluator.output())

        single = self.tmp / "single"
        code, text = self.run_tool("reloc-eval", "--ratios", ratio, "--schemes", ",".join(SCHEMES),
                                   "--jobs", "1", "--viewpoints", "--out", single, timeout_s=120)
        self.assertEqual(code, 0, text)

        multi_rows = read(out / "viewpoints.csv")
        single_rows = read(single / "viewpoints.csv")
        self.assertEqual(len(single_rows), 400 * len(SCHEMES))
        self.assertEqual(sorted(multi_rows), sorted(single_rows))
        for key, expected in single_rows.items():
            for column in COLUMNS:
                self.assertEqual(multi_rows[key][column], expected[column], f"{key} {column}")


if __name__ == "__main__":
    unittest.main()
