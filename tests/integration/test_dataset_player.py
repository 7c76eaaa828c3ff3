"""The dataset player (services/dataset-player) in place of the simulator, on real data: UTIAS
MR.CLAM Dataset 6, robot 1 (scenarios/mrclam6-robot1.textproto). The data is not in the
repository; it is read from $RELOC_DATA_DIR or ../shared/data, and these tests are skipped when
it is not there (it is outside the repository, unlike a tool scripts/setup installs).
- the whole pipeline, one process per stage in lockstep, gives the in-process estimates,
  viewpoint by viewpoint, for every scheme;
- the five robots of the dataset together in one run, through one pipeline (one process per
  stage, each keeping every robot's state apart): each robot's estimates are those of its run
  alone in-process;
- a malformed data file stops the player before any DDS, with the file and line named;
- a missing dataset says where it was looked for;
- the sensor and odometry models measured from the data print the scenario's sections, and a
  window of no length is refused."""

import json
import shutil
import unittest

from harness import MRCLAM_DATASET6 as DATASET
from harness import SOURCE_DIR, PipelineTestCase, read_viewpoints

SCENARIO = SOURCE_DIR / "scenarios" / "mrclam6-robot1.textproto"
SCHEMES = ("hybrid", "depth-first")
CONFIG_ERROR_EXIT = 2


@unittest.skipUnless((DATASET / "Barcodes.dat").exists(), f"no MR.CLAM Dataset 6 at {DATASET}")
class DatasetPlayerTest(PipelineTestCase):

    def test_the_pipeline_on_real_data_gives_the_in_process_estimates(self):
        out = self.tmp / "multi"
        evaluator = self.start_pipeline("0.2", out, schemes=SCHEMES, scenario=SCENARIO)
        self.assertEqual(evaluator.wait(200), 0, self.outputs())
        player = self.processes[0]
        self.assertEqual(player.wait(30), 0, player.output())
        player.wait_for_line("robot 1:", 1)
        single = self.in_process_estimates("0.2", SCHEMES, scenario=SCENARIO)
        viewpoints = len(single) // len(SCHEMES)
        self.assertGreater(viewpoints, 1000)
        self.assert_same_estimates(read_viewpoints(out / "viewpoints.csv"), single, SCHEMES,
                                   viewpoints=viewpoints)

    def test_five_robots_through_one_pipeline_each_give_their_run_alone(self):
        out = self.tmp / "fleet"
        robots = (1, 2, 3, 4, 5)
        part = ("dataset.duration_s=240",)
        evaluator = self.start_pipeline("0.2", out, schemes=SCHEMES, scenario=SCENARIO,
                                        settings=part,
                                        source_args=("--robots", ",".join(map(str, robots))))
        self.assertEqual(evaluator.wait(200), 0, self.outputs())
        player = self.processes[0]
        self.assertEqual(player.wait(30), 0, player.output())
        self.assertIn("of 5 robot(s)", player.output())
        for robot in robots:
            single = self.in_process_estimates("0.2", SCHEMES, scenario=SCENARIO,
                                               settings=(*part, f"dataset.robot={robot}"))
            viewpoints = len(single) // len(SCHEMES)
            self.assertGreater(viewpoints, 100, robot)
            with self.subTest(robot=robot):
                self.assert_same_estimates(read_viewpoints(out / f"robot-{robot}" /
                                                           "viewpoints.csv"),
                                           single, SCHEMES, viewpoints=viewpoints)

    def test_a_malformed_file_is_named_by_file_and_line(self):
        copy = self.tmp / "dataset"
        shutil.copytree(DATASET, copy)
        path = copy / "Robot1_Odometry.dat"
        lines = path.read_text().splitlines(keepends=True)
        lines[100] = "1248444190.5 0.086 oops\n"
        path.write_text("".join(lines))
        code, text = self.run_tool("dataset-player", "--scenario", SCENARIO, "--dataset-dir", copy,
                                   "--expect", "nobody")
        self.assertEqual(code, CONFIG_ERROR_EXIT, text)
        self.assertIn("Robot1_Odometry.dat:101: 'oops' is not a number", text)

    def test_a_missing_dataset_says_where_it_looked(self):
        code, text = self.run_tool("dataset-player", "--scenario", SCENARIO, "--dataset-dir",
                                   self.tmp / "nothing-here", "--expect", "nobody")
        self.assertEqual(code, CONFIG_ERROR_EXIT, text)
        self.assertIn("not found", text)
        self.assertIn(str(self.tmp / "nothing-here"), text)

    def test_the_measured_models_print_the_scenarios_sections(self):
        code, text = self.run_tool("dataset-player", "--scenario", SCENARIO, "--sensor-model",
                                   "--odometry-model", "--robots", "1,2")
        self.assertEqual(code, 0, text)
        lines = [json.loads(line) for line in text.splitlines() if line.startswith("{")]
        self.assertEqual(len(lines), 2, text)
        sensor, odometry = lines
        self.assertTrue(sensor["laser"].startswith("laser { max_range_m: "), sensor)
        self.assertEqual(odometry["robots"], [1, 2])
        self.assertEqual(odometry["window_s"], 10)
        self.assertTrue(odometry["odometry"].startswith("odometry { translation_sigma_ratio: "),
                        odometry)
        self.assertGreater(odometry["windows"], 100)
        code, text = self.run_tool("dataset-player", "--scenario", SCENARIO, "--odometry-model",
                                   "--odometry-window-s", "0")
        self.assertEqual(code, CONFIG_ERROR_EXIT, text)
        self.assertIn("window must be a positive number", text)
        code, text = self.run_tool("dataset-player", "--scenario", SCENARIO,
                                   "--odometry-window-s", "30", "--expect", "nobody")
        self.assertEqual(code, CONFIG_ERROR_EXIT, text)
        self.assertIn("--odometry-model", text)


if __name__ == "__main__":
    unittest.main()
