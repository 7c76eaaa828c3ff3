"""The whole pipeline as separate processes in lockstep: sensor-simulator -> landmark-detector ->
seif -> three ransac-relocators side by side (hybrid, depth-first, breadth-first) -> a consumer
of their keyed estimates. Every estimate arrives, each relocator ends where the same cores end in
one process (reloc-eval, same scenario and seed), and a relocator killed mid-run and restarted
resumes from the latched map and the local maps that follow."""

import csv
import re
import signal
import time
import unittest

from harness import RESTART_DELAY_S, PipelineTestCase, restart_profile

SCHEMES = ("hybrid", "depth-first", "breadth-first")


class RelocatorPipelineTest(PipelineTestCase):

    def start_pipeline(self, schemes, extra_expect=()):
        expect = []
        for name in ("landmark-detector", "seif", *schemes, "mon", *extra_expect):
            expect += ["--expect", name]
        self.start("sensor-simulator", *expect)
        self.start("landmark-detector", "--exit-when-done")
        self.start("seif", "--exit-when-done")

    def test_every_estimate_arrives_and_equals_the_in_process_result(self):
        self.start_pipeline(SCHEMES)
        relocators = [self.start("ransac-relocator", "--scheme", s, "--exit-when-done", name=s)
                      for s in SCHEMES]
        summary = self.tmp / "mon.json"
        mon = self.start("topic-monitor", "--name", "mon", "--ack", "--estimates", *SCHEMES,
                         "--timeout-s", "150", "--summary", summary)
        self.assertEqual(mon.wait(180), 0, mon.output())
        for r in relocators:
            self.assertEqual(r.wait(30), 0, r.output())
            self.assertIn("400 estimates published", r.wait_for_line("done:", 5))
        s = self.read_json(summary)
        self.assertTrue(s["clean"], s)
        self.assertEqual(s["estimates_unexpected"], 0)

        out_dir = self.tmp / "eval"
        code, out = self.run_tool("reloc-eval", "--ratios", "0.5", "--schemes", ",".join(SCHEMES),
                                  "--jobs", "1", "--out", out_dir, timeout_s=120)
        self.assertEqual(code, 0, out)
        with open(out_dir / "results.csv") as f:
            in_process = {row["scheme"]: row for row in csv.DictReader(f)}
        for scheme in SCHEMES:
            e = s["estimates"][scheme]
            self.assertEqual(e["stream"]["accepted"], 400, scheme)
            self.assertEqual(e["seq"], 400, scheme)
            self.assertEqual(e["hypotheses"], int(in_process[scheme]["hypotheses_final"]), scheme)
            self.assertAlmostEqual(e["error_m"], float(in_process[scheme]["goal_error_m"]),
                                   places=6, msg=scheme)
        # The default scenario (change 0.5, seed 1): the hybrid relocates and says so.
        self.assertEqual(s["estimates"]["hybrid"]["state"], "relocated")
        self.assertLess(s["estimates"]["hybrid"]["error_m"], 2.0)

    def test_a_killed_relocator_restarts_and_resumes(self):
        restart_profile(self)
        self.start_pipeline(("hybrid",))
        first = self.start("ransac-relocator", "--scheme", "hybrid", name="hybrid-1")
        summary = self.tmp / "mon.json"
        mon = self.start("topic-monitor", "--name", "mon", "--ack", "--estimates", "hybrid",
                         "--timeout-s", "150", "--summary", summary)
        first.wait_for_line("viewpoint 100:", 60)
        first.signal(signal.SIGKILL)
        first.wait(10)
        time.sleep(RESTART_DELAY_S)  # after the lease; over UDP (harness.RESTART_PROFILE)
        second = self.start("ransac-relocator", "--scheme", "hybrid", "--exit-when-done",
                            name="hybrid-2")
        # Exit 1 when a stream was not clean: repeats of the restart are allowed, checked below.
        self.assertIn(mon.wait(180), (0, 1), mon.output())
        self.assertEqual(second.wait(30), 0, second.output())
        second.wait_for_line("global map:", 1)
        s = self.read_json(summary)
        self.assertTrue(s["complete"], s)
        e = s["estimates"]["hybrid"]
        # Every viewpoint has an estimate; a restarted relocator may repeat a few the first one
        # had already published (its reader gets the writer's recent history), never miss one.
        self.assertEqual(e["stream"]["missing"], 0)
        self.assertEqual(e["seq"], 400)
        self.assertEqual(e["state"], "relocated")
        self.assertLess(e["error_m"], 2.0)
        # It could not use the deltas of the writer's history (32) and asked SEIF for a whole
        # local map: the next live one was whole (a period would have left up to 15 more).
        seif = next(p for p in self.processes if p.name == "seif")
        self.assertIn("'hybrid' could not use local_map", seif.output())
        undecoded = int(re.search(r"(\d+) local maps without their base",
                                  second.wait_for_line("done:", 1)).group(1))
        self.assertLessEqual(undecoded, 32 + 2, second.output())


if __name__ == "__main__":
    unittest.main()
