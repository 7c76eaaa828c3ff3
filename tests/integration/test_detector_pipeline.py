"""sensor-simulator -> landmark-detector -> consumer, three processes in lockstep: every
viewpoint's features arrive, the detector meets its targets against ground truth, and the
multi-process result equals the in-process one (detector-eval, same cores, same seed)."""

import json
import signal
import unittest

from harness import SOURCE_DIR, PipelineTestCase


class DetectorPipelineTest(PipelineTestCase):

    def test_features_of_every_viewpoint_reach_a_consumer_and_meet_the_targets(self):
        sim = self.start("sensor-simulator", "--expect", "landmark-detector", "--expect", "mon")
        det = self.start("landmark-detector", "--exit-when-done")
        summary = self.tmp / "mon.json"
        mon = self.start("topic-monitor", "--name", "mon", "--ack", "--features", "--timeout-s",
                         "150", "--summary", summary)
        self.assertEqual(mon.wait(180), 0, mon.output())
        self.assertEqual(sim.wait(30), 0, sim.output())
        self.assertEqual(det.wait(30), 0, det.output())
        s = self.read_json(summary)
        self.assertEqual(s["viewpoints_complete"], 400)
        self.assertEqual(s["features"]["accepted"], 400)
        self.assertEqual(s["features"]["missing"], 0)
        self.assertTrue(s["clean"])
        quality = s["detector"]
        self.assertEqual(quality["viewpoints_scored"], 399)
        self.assertGreaterEqual(quality["precision"], 0.99)
        self.assertGreaterEqual(quality["recall"], 0.95)
        self.assertIn("0 non-finite", det.output())

        # The same cores in one process give the very same features.
        code, out = self.run_tool("detector-eval", "--seeds", "1", "--json")
        self.assertEqual(code, 0, out)
        in_process = json.loads(out.splitlines()[0])
        self.assertEqual(quality["emitted"], in_process["emitted"])
        self.assertEqual(quality["static_returns"], in_process["static_returns"])
        self.assertAlmostEqual(quality["precision"], in_process["precision"], places=6)
        self.assertAlmostEqual(quality["recall"], in_process["recall"], places=6)

    def test_a_restarted_simulator_is_followed_by_detector_and_monitor(self):
        # Run 1 stalls before its first viewpoint (a consumer that never comes), is stopped,
        # and run 2 starts: the long-lived detector and monitor must drop run 1 and finish run 2.
        first = self.start("sensor-simulator", "--expect", "landmark-detector", "--expect", "mon",
                           "--expect", "never-comes", name="simulator-1")
        det = self.start("landmark-detector", "--exit-when-done")
        summary = self.tmp / "mon.json"
        mon = self.start("topic-monitor", "--name", "mon", "--ack", "--features", "--timeout-s",
                         "150", "--summary", summary)
        mon.wait_for_line("global map:", 60)
        det.wait_for_line("run ", 60)
        first.signal(signal.SIGINT)
        self.assertEqual(first.wait(20), 1, first.output())
        second = self.start("sensor-simulator", "--expect", "landmark-detector", "--expect", "mon",
                            "--seed", "2", name="simulator-2")
        self.assertEqual(mon.wait(180), 0, mon.output())
        self.assertEqual(second.wait(30), 0, second.output())
        self.assertEqual(det.wait(30), 0, det.output())
        self.assertIn("replaces run", mon.output())
        self.assertIn("replaces run", det.output())
        s = self.read_json(summary)
        self.assertEqual(s["viewpoints_complete"], 400)
        self.assertEqual(s["features"]["accepted"], 400)
        self.assertTrue(s["clean"])
        self.assertGreaterEqual(s["detector"]["precision"], 0.99)

    def test_free_mode_over_udp_loses_no_viewpoint(self):
        # Regression: with bounded keep-all readers, samples that arrived before run_info (so
        # before the detector could take them) filled its odometry reader and Fast DDS 2.9 never
        # recovered the stream: 246 of 400 viewpoints lost over UDP. Readers are now unbounded.
        profile = SOURCE_DIR / "common" / "profiles" / "localhost-udp.xml"
        det = self.start("landmark-detector", "--exit-when-done", "--dds-profile", profile)
        summary = self.tmp / "free.json"
        # The monitor's ready (--ack) waits for its features reader to match the detector: in
        # free mode the source waits for the consumers' ready, and a features reader that matched
        # later would find the first features gone from the detector's history.
        mon = self.start("topic-monitor", "--name", "free", "--ack", "--features", "--timeout-s",
                         "150", "--summary", summary, "--dds-profile", profile)
        sim = self.start("sensor-simulator", "--mode", "free", "--expect", "landmark-detector",
                         "--expect", "free", "--wait-readers", "2", "--wait-truth-readers", "1",
                         "--dds-profile", profile)
        self.assertEqual(mon.wait(180), 0, mon.output())
        self.assertEqual(sim.wait(60), 0, sim.output())
        self.assertEqual(det.wait(30), 0, det.output())
        self.assertNotIn("did not acknowledge", sim.output())
        final = det.wait_for_line("done:", 5)
        self.assertIn("400 viewpoints published", final)
        self.assertIn("0 scans without odometry", final)
        s = self.read_json(summary)
        self.assertEqual(s["features"]["accepted"], 400)
        self.assertTrue(s["clean"])


if __name__ == "__main__":
    unittest.main()
