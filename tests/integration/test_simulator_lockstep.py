"""The simulator as its own process in lockstep with separate consumer processes."""

import unittest

from harness import SOURCE_DIR, PipelineTestCase


class SimulatorLockstepTest(PipelineTestCase):

    def test_every_viewpoint_arrives_in_order_none_lost_or_duplicated(self):
        world = self.describe()
        sim = self.start("sensor-simulator", "--expect", "mon")
        summary = self.tmp / "mon.json"
        mon = self.start("topic-monitor", "--name", "mon", "--ack", "--timeout-s", "120",
                         "--summary", summary)
        self.assertEqual(mon.wait(150), 0, mon.output())
        self.assertEqual(sim.wait(30), 0, sim.output())
        s = self.read_json(summary)
        self.assertTrue(s["complete"])
        self.assertEqual(s["viewpoints_expected"], world["viewpoints"])
        self.assertEqual(s["viewpoints_complete"], 400)
        for stream in ("odometry", "scan", "ground_truth"):
            with self.subTest(stream=stream):
                self.assertEqual(s[stream]["accepted"], 400)
                self.assertEqual(s[stream]["missing"], 0)
                self.assertEqual(s[stream]["duplicates"], 0)
                self.assertEqual(s[stream]["out_of_order"], 0)
        self.assertEqual(s["global_map_landmarks"], world["global_map_landmarks"])
        self.assertGreater(s["moving_returns"], 0)

    def test_two_consumers_gate_the_simulator_together(self):
        scenario = self.tmp / "quick-warn.textproto"
        scenario.write_text(self.paper_text().replace("lockstep_warn_after_s: 5",
                                                      "lockstep_warn_after_s: 0.3"))
        sim = self.start("sensor-simulator", "--scenario", scenario, "--expect", "a", "--expect",
                         "b", "--seed", "5", "--log-level", "debug")
        sa, sb = self.tmp / "a.json", self.tmp / "b.json"
        a = self.start("topic-monitor", "--name", "a", "--ack", "--timeout-s", "120", "--summary", sa)
        sim.wait_for_line("waiting for consumers: a, b", 60)
        # Only `a` is there: the simulator names `b` as missing and publishes no viewpoint.
        sim.wait_for_line("viewpoint 0 still waits for: b", 60)
        self.assertNotIn("viewpoint 1/400", sim.output())
        b = self.start("topic-monitor", "--name", "b", "--ack", "--timeout-s", "120", "--summary", sb)
        self.assertEqual(a.wait(150), 0, a.output())
        self.assertEqual(b.wait(150), 0, b.output())
        self.assertEqual(sim.wait(30), 0, sim.output())
        for summary in (sa, sb):
            s = self.read_json(summary)
            self.assertEqual(s["viewpoints_complete"], 400)
            self.assertTrue(s["clean"])

    def test_a_late_joiner_still_receives_the_global_map_whole(self):
        world = self.describe()
        # In parts of 300 landmarks: 14 instances of the keyed topic, each latched.
        sim = self.start("sensor-simulator", "--expect", "gate", "--map-part-landmarks", "300")
        # The map is published before any consumer exists; join only afterwards.
        sim.wait_for_line("published run_info and global map", 60)
        late = self.tmp / "late.json"
        joiner = self.start("topic-monitor", "--name", "late", "--map-only", "--timeout-s", "60",
                            "--summary", late)
        self.assertEqual(joiner.wait(90), 0, joiner.output())
        self.assertEqual(self.read_json(late)["global_map_landmarks"],
                         world["global_map_landmarks"])
        self.assertEqual(self.read_json(late)["global_map_parts"],
                         -(-world["global_map_landmarks"] // 300))
        # The simulator is still waiting for its lockstep consumer; let the run finish.
        gate = self.start("topic-monitor", "--name", "gate", "--ack", "--timeout-s", "120")
        self.assertEqual(gate.wait(150), 0, gate.output())
        self.assertEqual(sim.wait(30), 0, sim.output())

    def test_free_mode_loses_nothing_either(self):
        summary = self.tmp / "free.json"
        mon = self.start("topic-monitor", "--name", "free", "--timeout-s", "120", "--summary", summary)
        sim = self.start("sensor-simulator", "--mode", "free", "--wait-readers", "1", "--wait-truth-readers", "1")
        self.assertEqual(mon.wait(150), 0, mon.output())
        self.assertEqual(sim.wait(60), 0, sim.output())
        s = self.read_json(summary)
        self.assertEqual(s["viewpoints_complete"], 400)
        self.assertTrue(s["clean"])

    def test_free_mode_with_expected_consumers_starts_at_their_ready(self):
        # A monitor that does not acknowledge sees nothing while the expected consumers are not
        # ready; once their ready acks came, the whole run follows freely.
        early = self.tmp / "early.json"
        sim = self.start("sensor-simulator", "--mode", "free", "--expect", "ghost,free")
        mon = self.start("topic-monitor", "--name", "early", "--timeout-s", "3", "--summary",
                         early)
        mon.wait(30)
        self.assertEqual(self.read_json(early)["viewpoints_complete"], 0)
        self.assertIsNone(sim.proc.poll(), sim.output())
        sim.wait_for_line("waiting for the consumers to be ready: free, ghost", 5)
        summary = self.tmp / "free.json"
        mon = self.start("topic-monitor", "--name", "free", "--ack", "--timeout-s", "120",
                         "--summary", summary)
        script = self.tmp / "ready.script"
        script.write_text("adopt-run\nack ghost 0\nsleep 1\n")
        ready = self.start("reloc-inject", "--script", script, "--timeout-s", "30")
        self.assertEqual(ready.wait(60), 0, ready.output())
        self.assertEqual(sim.wait(60), 0, sim.output())
        self.assertEqual(mon.wait(150), 0, mon.output())
        self.assertEqual(self.read_json(summary)["viewpoints_complete"], 400)

    def test_the_global_map_arrives_whole_over_udp_alone(self):
        # No shared memory, and twice the paper's density: the ~128 KB map exceeds one UDP
        # datagram (64 KB) and must be fragmented and reassembled.
        profile = SOURCE_DIR / "common" / "profiles" / "localhost-udp.xml"
        scenario = self.tmp / "dense.textproto"
        scenario.write_text(self.paper_text().replace("landmark_count: 20000",
                                                      "landmark_count: 40000"))
        world = self.describe("--scenario", scenario)
        self.assertGreater(world["global_map_landmarks"] * 16, 65500)
        sim = self.start("sensor-simulator", "--scenario", scenario, "--expect", "udp",
                         "--dds-profile", profile)
        summary = self.tmp / "udp.json"
        mon = self.start("topic-monitor", "--name", "udp", "--ack", "--timeout-s", "120",
                         "--summary", summary, "--dds-profile", profile)
        self.assertEqual(mon.wait(150), 0, mon.output())
        self.assertEqual(sim.wait(30), 0, sim.output())
        self.assertIn("localhost-udp.xml", sim.output())
        s = self.read_json(summary)
        self.assertEqual(s["global_map_landmarks"], world["global_map_landmarks"])
        self.assertEqual(s["viewpoints_complete"], 400)
        self.assertTrue(s["clean"])

    def test_realtime_mode_paces_the_viewpoints(self):
        # 400 viewpoints at 400 Hz take at least one second (a lower bound only: never flaky).
        summary = self.tmp / "rt.json"
        mon = self.start("topic-monitor", "--name", "rt", "--timeout-s", "120", "--summary", summary)
        sim = self.start("sensor-simulator", "--mode", "realtime", "--rate", "400",
                         "--wait-readers", "1", "--wait-truth-readers", "1")
        self.assertEqual(mon.wait(150), 0, mon.output())
        self.assertEqual(sim.wait(60), 0, sim.output())
        s = self.read_json(summary)
        self.assertEqual(s["viewpoints_complete"], 400)
        self.assertTrue(s["clean"])
        self.assertGreaterEqual(s["elapsed_s"], 0.99)


if __name__ == "__main__":
    unittest.main()
