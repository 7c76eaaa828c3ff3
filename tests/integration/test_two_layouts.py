"""One system, two layouts: the same scenario and seed run as separate processes in lockstep
(simulator, detector, seif, three relocators, evaluator) and in one process (reloc-eval, the same
cores by function calls) give identical estimates for every scheme and every viewpoint. The
global map crosses in nine parts (the relocators put it back together in the map's order). Also
with four viewpoints in flight (timing.lockstep_window 4: the stages work on consecutive
viewpoints at once)."""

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

    def test_four_viewpoints_in_flight_give_the_same_estimates(self):
        ratio = "0.4"
        out = self.tmp / "window"
        evaluator = self.start_pipeline(ratio, out, settings=("timing.lockstep_window=4",))
        self.assertEqual(evaluator.wait(180), 0, evaluator.output())
        self.assert_same_estimates(read_viewpoints(out / "viewpoints.csv"),
                                   self.in_process_estimates(ratio))
        source = self.processes[0]
        self.assertEqual(source.wait(30), 0, source.output())
        self.assertIn("4 viewpoints in flight", source.output())


if __name__ == "__main__":
    unittest.main()
