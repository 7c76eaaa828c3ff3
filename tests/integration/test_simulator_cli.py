"""The simulator's command line and scenario checks, as a user meets them: exit status 2 and a
message that names the file position or the field, before any DDS entity exists."""

import unittest

from harness import PipelineTestCase


class SimulatorCliTest(PipelineTestCase):

    def write(self, name, text):
        path = self.tmp / name
        path.write_text(text)
        return path

    def test_a_malformed_scenario_exits_2_naming_file_line_and_column(self):
        bad = self.write("bad.textproto", 'name: "x"\nworld {\n  landmark_count: many\n}\n')
        code, out = self.run_tool("sensor-simulator", "--scenario", bad, "--expect", "x")
        self.assertEqual(code, 2, out)
        self.assertIn(f"{bad}:3:", out)

    def test_an_unknown_field_exits_2(self):
        bad = self.write("typo.textproto", 'name: "x"\nchange { ration: 0.5 }\n')
        code, out = self.run_tool("sensor-simulator", "--scenario", bad, "--expect", "x")
        self.assertEqual(code, 2, out)
        self.assertIn("ration", out)

    def test_an_out_of_range_override_exits_2_naming_the_field_and_range(self):
        code, out = self.run_tool("sensor-simulator", "--change-ratio", "1.5", "--expect", "x")
        self.assertEqual(code, 2, out)
        self.assertIn("change.ratio: is 1.5, allowed [0, 1)", out)

    def test_a_missing_scenario_file_exits_2(self):
        code, out = self.run_tool("sensor-simulator", "--scenario", self.tmp / "none.textproto")
        self.assertEqual(code, 2, out)
        self.assertIn("cannot open", out)

    def test_lockstep_without_consumers_exits_2_and_says_how_to_fix_it(self):
        code, out = self.run_tool("sensor-simulator")
        self.assertEqual(code, 2, out)
        self.assertIn("--expect", out)

    def test_a_missing_dds_profile_exits_2(self):
        code, out = self.run_tool("sensor-simulator", "--expect", "x", "--dds-profile",
                                  self.tmp / "nope.xml", "--domain", "99")
        self.assertEqual(code, 2, out)
        self.assertIn("DDS profile file not found", out)

    def test_an_unknown_flag_exits_2(self):
        code, out = self.run_tool("sensor-simulator", "--no-such-flag")
        self.assertEqual(code, 2, out)

    def test_help_documents_every_option(self):
        code, out = self.run_tool("sensor-simulator", "--help")
        self.assertEqual(code, 0, out)
        for flag in ("--scenario", "--set", "--change-ratio", "--seed", "--mode", "--rate",
                     "--domain", "--log-level", "--expect", "--dds-profile",
                     "--map-part-landmarks"):
            self.assertIn(flag, out)

    def test_set_overrides_a_scenario_field_and_its_flag_wins_after_it(self):
        world = self.describe("--set", "world.landmark_count=10000", "--set", "change.ratio=0.1",
                              "--set", "path.goal={x_m: 0 y_m: 0}", "--change-ratio", "0.25")
        self.assertEqual(world["landmarks"], 10000)
        self.assertEqual(world["changed"], 2500)
        self.assertEqual(world["viewpoints"], 200)

    def test_a_bad_set_exits_2_naming_it(self):
        code, out = self.run_tool("sensor-simulator", "--expect", "x", "--set", "world.count=3")
        self.assertEqual(code, 2, out)
        self.assertIn("--set 'world.count=3': World has no field 'count'", out)
        code, out = self.run_tool("sensor-simulator", "--expect", "x", "--set", "change.ratio=2")
        self.assertEqual(code, 2, out)
        self.assertIn("change.ratio: is 2, allowed [0, 1)", out)

    def test_describe_reports_the_papers_world(self):
        world = self.describe("--change-ratio", "0.25", "--seed", "3")
        self.assertEqual(world["landmarks"], 20000)
        self.assertEqual(world["changed"], 5000)
        self.assertEqual(world["viewpoints"], 400)
        self.assertEqual(world["seed"], 3)
        self.assertGreater(world["global_map_landmarks"], 3500)
        self.assertLess(world["global_map_landmarks"], 4500)


if __name__ == "__main__":
    unittest.main()
