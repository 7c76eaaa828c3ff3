"""Several robots in one run (a fleet), through one multi-process pipeline (one process per
stage, each keeping every robot's state apart): the simulator's fleet of 16 robots in the paper's
world, each among the others' moving objects. Every robot's estimates equal, viewpoint by
viewpoint, its run alone in-process (reloc-eval with fleet.robot set: the same robot seeing the
same fleet). (The dataset player's fleet is in test_dataset_player.)"""

import unittest

from harness import PipelineTestCase, read_viewpoints

SCHEMES = ("hybrid",)
ROBOTS = 16
# The paper's world and map, a shorter path: 80 m across the mapped area, 160 viewpoints a robot.
PART = ("path.start.y_m=-40", "path.goal.y_m=40")


class FleetTest(PipelineTestCase):

    def test_sixteen_simulated_robots_each_give_their_run_alone(self):
        out = self.tmp / "fleet"
        evaluator = self.start_pipeline("0.3", out, schemes=SCHEMES, settings=PART,
                                        source_args=("--robots", str(ROBOTS)))
        self.assertEqual(evaluator.wait(300), 0, self.outputs())
        source = self.processes[0]
        self.assertEqual(source.wait(30), 0, source.output())
        self.assertIn(f"of {ROBOTS} robot(s)", source.output())
        for robot in range(1, ROBOTS + 1):
            single = self.in_process_estimates(
                "0.3", SCHEMES, settings=(*PART, f"fleet.robots={ROBOTS}", f"fleet.robot={robot}"))
            with self.subTest(robot=robot):
                self.assert_same_estimates(
                    read_viewpoints(out / f"robot-{robot}" / "viewpoints.csv"), single, SCHEMES,
                    viewpoints=160)

    def test_a_fleet_that_leaves_the_world_is_refused_naming_the_field(self):
        code, text = self.run_tool("sensor-simulator", "--robots", "100", "--expect", "nobody")
        self.assertEqual(code, 2, text)
        self.assertIn("fleet", text)
        self.assertIn("world.bounds", text)


if __name__ == "__main__":
    unittest.main()
