"""sensor-simulator -> landmark-detector -> seif -> consumer, four processes in lockstep: every
viewpoint's local map reaches the consumer, and the last one is exactly what the same cores give
in one process (seif-eval, same scenario and seed)."""

import csv
import json
import unittest

from harness import PipelineTestCase


class SeifPipelineTest(PipelineTestCase):

    def test_every_local_map_arrives_and_equals_the_in_process_result(self):
        sim = self.start("sensor-simulator", "--expect", "landmark-detector", "--expect", "seif",
                         "--expect", "mon")
        det = self.start("landmark-detector", "--exit-when-done")
        seif = self.start("seif", "--exit-when-done")
        summary = self.tmp / "mon.json"
        mon = self.start("topic-monitor", "--name", "mon", "--ack", "--local-map", "--timeout-s",
                         "150", "--summary", summary)
        self.assertEqual(mon.wait(180), 0, mon.output())
        for p in (sim, det, seif):
            self.assertEqual(p.wait(30), 0, p.output())
        s = self.read_json(summary)
        self.assertTrue(s["clean"])
        self.assertEqual(s["local_map"]["accepted"], 400)
        self.assertEqual(s["local_map"]["missing"], 0)
        last = s["last_local_map"]
        self.assertEqual(last["seq"], 400)
        self.assertGreater(last["observed"], 0)
        self.assertIn("400 local maps published", seif.wait_for_line("done:", 5))

        trace = self.tmp / "trace"
        code, out = self.run_tool("seif-eval", "--seeds", "1", "--json", "--trace", trace)
        self.assertEqual(code, 0, out)
        in_process = json.loads(out.splitlines()[0])
        # The trace: one line per return that reached SEIF; those placed on a landmark are the
        # associations the summary counts, and every landmark was created by one of them.
        with open(f"{trace}.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        placed = [r for r in rows if int(r["landmark"]) >= 0]
        self.assertEqual(len(placed), in_process["associations"])
        self.assertEqual(sum(r["created"] == "1" for r in rows), in_process["map_size"])
        self.assertEqual(int(rows[-1]["seq"]), 400)
        self.assertEqual(last["landmarks"], in_process["map_size"])
        for axis in ("robot_x_m", "robot_y_m", "robot_theta_rad"):
            self.assertAlmostEqual(last[axis], in_process[axis], places=9, msg=axis)
        # The accuracy targets on the default scenario (seed 1), which the multi-process
        # run above reproduces: association error, landmark RMS and goal error in the start frame.
        self.assertLessEqual(in_process["association_error"], 0.005, out)
        self.assertLessEqual(in_process["landmark_rms_m"], 0.2, out)
        self.assertLessEqual(in_process["goal_error_m"], 0.5, out)
        self.assertLess(in_process["goal_error_m"], in_process["dead_reckoning_goal_error_m"], out)
        # What the relocator was given, viewpoint by viewpoint: hardly a mover or a copy, and
        # the rest in the true shape to centimetres.
        self.assertLessEqual(in_process["published_mover_share"], 0.01, out)
        self.assertLessEqual(in_process["published_copy_share"], 0.01, out)
        self.assertGreaterEqual(in_process["published_shape_m"], 0.0, out)
        self.assertLessEqual(in_process["published_shape_m"], 0.05, out)

    def test_with_both_oracles_no_mover_or_copy_is_published(self):
        code, out = self.run_tool("seif-eval", "--seeds", "1", "--json", "--oracle", "both")
        self.assertEqual(code, 0, out)
        r = json.loads(out.splitlines()[0])
        self.assertEqual(r["published_mover_share"], 0.0, out)
        self.assertEqual(r["published_copy_share"], 0.0, out)
        self.assertEqual(r["duplicate_landmarks"], 0, out)
        self.assertLessEqual(r["published_shape_m"], 0.05, out)

    def test_an_oracle_that_only_changes_what_the_relocator_is_given_is_refused(self):
        code, out = self.run_tool("seif-eval", "--seeds", "1", "--oracle", "movers-hidden")
        self.assertEqual(code, 2, out)
        self.assertIn("use reloc-eval", out)

    def test_an_unwritable_trace_is_a_clear_error(self):
        code, out = self.run_tool("seif-eval", "--seeds", "1", "--trace",
                                  self.tmp / "missing" / "trace")
        self.assertEqual(code, 2, out)
        self.assertIn("seif-eval: cannot write", out)


if __name__ == "__main__":
    unittest.main()
