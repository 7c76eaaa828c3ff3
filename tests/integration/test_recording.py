"""The recorder and the player (tools/recorder, tools/player; docs/recording.md):
- a live run in lockstep is recorded whole (every topic, the scenario embedded);
- replayed from the local maps to a new relocator, and from the sensors to a new detector, SEIF
  and relocator, in lockstep, it gives the live run's estimates, viewpoint by viewpoint;
- a fleet's recording (three robots) replayed either way gives every robot's live estimates;
- a recording cut short is played up to its last whole viewpoint, the damage's offset named;
  a file that is not a recording is refused with a reason (exit 2), nothing crashes;
- a recorder that joins a run late asks SEIF for a whole local map;
- the recording is MCAP that the reference reader (@mcap/core, tests/js) reads whole: every
  message in the summary's statistics and decoded against its channel's schema (IDL; the
  visualization channels protobuf, compared field by field with Foxglove's own schemas), one
  per viewpoint on each stream."""

import json
import unittest

from harness import (ESTIMATE_COLUMNS, PipelineTestCase, js_missing, read_viewpoints, run_js,
                     skip_unless)

CONFIG_ERROR_EXIT = 2


class RecordingTest(PipelineTestCase):

    def record_live_run(self, source_args=(), settings=()):
        live = self.tmp / "live"
        rec = self.tmp / "rec"
        # Every stage and the recorder with the same --set: the recording embeds the scenario
        # as the stages ran it (its name names the file too).
        renamed = ("--set", "name=paper-set")
        for setting in settings:
            renamed += ("--set", setting)
        self.start("sensor-simulator", "--change-ratio", "0.3", "--expect",
                   "landmark-detector,seif,hybrid,evaluator,recorder", *renamed, *source_args)
        self.start("landmark-detector", "--exit-when-done", *renamed)
        self.start("seif", "--exit-when-done", *renamed)
        self.start("ransac-relocator", "--scheme", "hybrid", "--exit-when-done", *renamed)
        evaluator = self.start("evaluator", "--schemes", "hybrid", "--out", live, "--timeout-s",
                               "150")
        recorder = self.start("recorder", "--out", rec, "--schemes", "hybrid", "--timeout-s",
                              "150", *renamed)
        self.assertEqual(evaluator.wait(180), 0, self.outputs())
        self.assertEqual(recorder.wait(60), 0, recorder.output())
        for p in self.processes:
            p.wait(30)
        self.processes.clear()
        files = list(rec.glob("paper-set-*.mcap"))
        self.assertEqual(len(files), 1, files)
        if source_args:
            return live, files[0]
        return read_viewpoints(live / "viewpoints.csv"), files[0]

    def assert_equal_estimates(self, replay, live):
        self.assertEqual(sorted(replay), sorted(live))
        for key, expected in live.items():
            for column in ESTIMATE_COLUMNS:
                self.assertEqual(replay[key][column], expected[column], f"{key} {column}")

    def replay(self, recording, start_from, out, stages):
        self.start("player", "--recording", recording, "--from", start_from, "--expect",
                   ",".join((*stages, "hybrid", "evaluator")))
        if "landmark-detector" in stages:
            self.start("landmark-detector", "--exit-when-done")
            self.start("seif", "--exit-when-done")
        self.start("ransac-relocator", "--scheme", "hybrid", "--exit-when-done")
        evaluator = self.start("evaluator", "--schemes", "hybrid", "--out", out, "--timeout-s",
                               "150")
        self.assertEqual(evaluator.wait(180), 0, self.outputs())
        for p in self.processes:
            self.assertEqual(p.wait(30), 0, p.output())
        self.processes.clear()
        return read_viewpoints(out / "viewpoints.csv") if (out / "viewpoints.csv").exists() else out

    def test_a_replay_from_the_local_maps_or_the_sensors_gives_the_live_estimates(self):
        live, recording = self.record_live_run()
        self.assertEqual(len(live), 400)
        code, text = self.run_tool("player", "--recording", recording, "--print-scenario")
        self.assertEqual(code, 0, text)
        self.assertIn('name: "paper-set"', text)
        self.assertIn("landmark_count: 20000", text)  # the rest of the file, as it was
        from_maps = self.replay(recording, "local-map", self.tmp / "from-maps", ())
        self.assert_equal_estimates(from_maps, live)
        from_sensors = self.replay(recording, "sensors", self.tmp / "from-sensors",
                                   ("landmark-detector", "seif"))
        self.assert_equal_estimates(from_sensors, live)

        # Cut short in the middle: played up to the last whole viewpoint, the offset named.
        data = recording.read_bytes()
        cut = self.tmp / "cut.mcap"
        cut.write_bytes(data[:len(data) // 2])
        player = self.start("player", "--recording", cut, "--from", "local-map", "--expect",
                            "hybrid,evaluator")
        self.start("ransac-relocator", "--scheme", "hybrid", "--exit-when-done")
        evaluator = self.start("evaluator", "--schemes", "hybrid", "--out", self.tmp / "cut",
                               "--timeout-s", "150")
        self.assertEqual(evaluator.wait(180), 0, self.outputs())
        self.assertEqual(player.wait(30), 0, player.output())
        line = player.wait_for_line("at offset", 1)
        self.assertIn("cut short", line)
        played = read_viewpoints(self.tmp / "cut" / "viewpoints.csv")
        self.assertGreater(len(played), 50)
        self.assertLess(len(played), 400)
        for key, row in played.items():  # what is played is what was recorded
            for column in ESTIMATE_COLUMNS:
                self.assertEqual(row[column], live[key][column], f"{key} {column}")

    def test_the_recording_is_mcap_that_the_reference_reader_reads_whole(self):
        live, recording = self.record_live_run()
        code, out, err = run_js("check_mcap.mjs", recording)
        self.assertEqual(code, 0, out + err)
        report = json.loads(out)
        self.assertEqual(report["errors"], [])
        topics = report["topics"]
        for topic in ("odometry", "scan", "ground_truth", "features", "local_map", "estimate"):
            with self.subTest(topic=topic):
                # One sample a viewpoint, each decoded, each of its own viewpoint.
                self.assertEqual(topics[topic]["messages"], len(live))
                self.assertEqual(topics[topic]["decoded"], len(live))
                self.assertEqual(topics[topic]["headers"], len(live))
                self.assertEqual(report["statistics"]["byTopic"][topic], len(live))
        # The visualization channels, in Foxglove's schemas (field by field as Foxglove's own,
        # or check_mcap reports an error): a map, and every viewpoint's true pose and the
        # hypothesis panel; the estimated pose, path and placed local map when there is a best
        # hypothesis.
        self.assertEqual(topics["/world/global_map"]["decoded"], 1)
        for topic in ("/robot1/true/pose", "/robot1/hybrid/hypothesis"):
            self.assertEqual(topics[topic]["decoded"], len(live), topic)
        for topic in ("/robot1/true/path", "/robot1/hybrid/pose", "/robot1/hybrid/path",
                      "/robot1/hybrid/local_map"):
            self.assertGreater(topics[topic]["decoded"], len(live) // 2, topic)
        self.assertGreaterEqual(topics["run_info"]["decoded"], 1)
        self.assertGreaterEqual(topics["global_map"]["decoded"], 1)
        self.assertGreater(report["statistics"]["chunks"], 0)
        self.assertEqual(report["metadata"]["reloc-recording"]["format"], "reloc-recording 3")
        self.assertEqual([a["name"] for a in report["attachments"]], ["scenario.textproto"])
        # The README's picture is drawn from these channels.
        picture = self.tmp / "channels.svg"
        code, out, err = run_js("draw_mcap.mjs", recording, picture)
        self.assertEqual(code, 0, out + err)
        self.assertEqual(json.loads(out)["schemes"], ["hybrid"])
        self.assertIn("<polyline", picture.read_text())

    def test_a_fleets_recording_replayed_gives_every_robots_live_estimates(self):
        robots = 3
        # 80 m of the paper's path: 160 viewpoints a robot.
        live, recording = self.record_live_run(
            ("--robots", str(robots)), ("path.start.y_m=-40", "path.goal.y_m=40"))
        for start_from, stages in (("local-map", ()), ("sensors", ("landmark-detector", "seif"))):
            out = self.replay(recording, start_from, self.tmp / f"fleet-from-{start_from}", stages)
            for robot in range(1, robots + 1):
                with self.subTest(start_from=start_from, robot=robot):
                    expected = read_viewpoints(live / f"robot-{robot}" / "viewpoints.csv")
                    self.assertEqual(len(expected), 160)
                    self.assert_equal_estimates(
                        read_viewpoints(out / f"robot-{robot}" / "viewpoints.csv"), expected)

    def test_a_recorder_that_joins_late_asks_for_a_whole_local_map(self):
        # Not a lockstep consumer: it joins a run under way, where the local map writer's history
        # holds only deltas; SEIF sends it a whole one. At 100 viewpoints a second the run lasts
        # 3 s after the recorder starts (in lockstep it raced the recorder's start: 1 s).
        self.start("sensor-simulator", "--change-ratio", "0.3", "--expect",
                   "landmark-detector,seif,hybrid", "--mode", "realtime", "--rate", "100")
        self.start("landmark-detector", "--exit-when-done")
        seif = self.start("seif", "--exit-when-done")
        relocator = self.start("ransac-relocator", "--scheme", "hybrid", "--exit-when-done")
        relocator.wait_for_line("viewpoint 100:", 120)
        recorder = self.start("recorder", "--out", self.tmp / "late", "--timeout-s", "120")
        self.assertEqual(relocator.wait(180), 0, relocator.output())
        seif.wait(30)
        recorder.wait(150)
        self.assertRegex(seif.output(), r"'recorder/recorder' could not use local_map \d+: the next one "
                                        r"goes out whole")
        self.assertRegex(seif.wait_for_line("done:", 1), r"whole \([1-9]\d* asked for\)")

    def test_a_file_that_is_not_a_recording_is_refused(self):
        junk = self.tmp / "junk.relocrec"
        junk.write_bytes(b"RELOCSF1" + b"\x07\x00\x00\x00\x03\x00\x00\x00abc")
        code, text = self.run_tool("player", "--recording", junk, "--from", "sensors",
                                   "--expect", "x")
        self.assertEqual(code, CONFIG_ERROR_EXIT, text)
        self.assertIn("not a recording", text)
        junk.write_bytes(b"hello")
        code, text = self.run_tool("player", "--recording", junk, "--expect", "x")
        self.assertEqual(code, CONFIG_ERROR_EXIT, text)
        self.assertIn("not a sample file", text)
        # MCAP, but not a recording: a Header record, then nothing that says it is one.
        header = b"\x01" + (8).to_bytes(8, "little") + b"\x00" * 8
        junk.write_bytes(b"\x89MCAP0\r\n" + header)
        code, text = self.run_tool("player", "--recording", junk, "--expect", "x")
        self.assertEqual(code, CONFIG_ERROR_EXIT, text)
        self.assertIn("not a recording", text)


if __name__ == "__main__":
    unittest.main()
