"""One system, two layouts: the same scenario and seed run as separate processes in lockstep
(simulator, detector, seif, three relocators, evaluator) and in one process (reloc-eval, the same
cores by function calls) give identical estimates for every scheme and every viewpoint. The
global map crosses in nine parts (the relocators put it back together in the map's order)."""

import unittest

from harness import PipelineTestCase, read_viewpoints


class TwoLayoutsTest(PipelineTestCase):

    def test_multi_process_and_in_process_estimates_are_identical(self):
        # A change ratio other than the default's, through the command line of both layouts.
        ratio = "0.6"
        out = self.tmp / "multi"
        evaluator = self.start_pipeline(ratio, out, source_args=("--map-part-landmarks", "500"))
        self.assertEqual(evaluator.wait(180), 0, evaluator.output())
        self.assert_same_estimates(read_viewpoints(out / "viewpoints.csv"),
                                   self.in_process_estimates(ratio))


if __name__ == "__main__":
    unittest.main()
