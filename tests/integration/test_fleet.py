"""Several robots in one run (a fleet), through one multi-process pipeline (one process per
stage, each keeping every robot's state apart): the simulator's fleet of 16 robots in the paper's
world, each among the others' moving objects. Every robot's estimates equal, viewpoint by
viewpoint, its run in-process (reloc-eval --robots all: each robot seeing the same fleet, a run
of its own), also with the relocator stage, or SEIF, as two instances sharing the robots; one of
two relocator, SEIF or detector instances killed mid-run (SIGKILL): its robots move to the other
and no viewpoint is lost; two processes under one instance name: logged, counted, and the run completes; a robot
whose source stops mid-run (a scripted source): the others complete, every stage ends its run
there and exits, and the evaluator's record of it says so.
(The dataset player's fleet is in test_dataset_player.)"""

import math
import time
import unittest

from harness import PipelineTestCase, read_viewpoints

SCHEMES = ("hybrid",)
ROBOTS = 16
# The paper's world and map, a shorter path: 80 m across the mapped area, 160 viewpoints a robot.
PART = ("path.start.y_m=-40", "path.goal.y_m=40")


CONSUMERS = ("landmark-detector", "seif", "hybrid", "evaluator")


def disappearing_robot_script():
    """Two robots of 6 viewpoints each, driving along x past three landmarks; robot 2's source
    stops after viewpoint 3 and the finished run_info says so."""
    lines = ["run 71 6 robots=2", "global-map -50 -50 50 50 4:1 5:-2 7:3"]
    lines += [f"wait-ack {name} 0" for name in CONSUMERS]
    for seq in range(1, 7):
        x = 0.5 * (seq - 1)
        returns = " ".join(f"{math.hypot(lx - x, ly):.6f}:{math.atan2(ly, lx - x):.6f}"
                           for lx, ly in ((4.0, 1.0), (5.0, -2.0), (7.0, 3.0)))
        for robot in ((1, 2) if seq <= 3 else (1,)):
            lines += [f"odometry {seq} 0.5 0 0 robot={robot}", f"scan {seq} robot={robot} {returns}",
                      f"truth {seq} {x} 0 0 robot={robot}"]
            lines += [f"wait-ack {name} {seq} robot={robot}" for name in CONSUMERS]
    lines.append("finish 2:3")
    return "\n".join(lines) + "\n"


class FleetTest(PipelineTestCase):

    def assert_each_robot_as_alone(self, out):
        """Every robot's record in `out` equals its run in-process (reloc-eval --robots all:
        each robot of the fleet a run of its own, the others among its moving objects)."""
        fleet = self.in_process_estimates("0.3", SCHEMES, settings=(*PART, f"fleet.robots={ROBOTS}"),
                                          robots="all")
        self.assertEqual(sorted(fleet), list(range(1, ROBOTS + 1)))
        for robot in range(1, ROBOTS + 1):
            with self.subTest(robot=robot):
                self.assert_same_estimates(
                    read_viewpoints(out / f"robot-{robot}" / "viewpoints.csv"), fleet[robot],
                    SCHEMES, viewpoints=160)

    def instances_share(self, instances):
        """The robots each of the exited `instances` handled when it said it was ready add up to
        all. (Not at its run_info: that may come before the other instances are heard.)"""
        owned = {}
        for name, p in instances.items():
            self.assertEqual(p.wait(30), 0, p.output())
            line = p.wait_for_line("ready:", 1)
            owned[name] = int(line.split("ready: ")[1].split(" of")[0])
        self.assertEqual(sum(owned.values()), ROBOTS, owned)
        self.assertTrue(all(n > 0 for n in owned.values()), owned)

    def test_sixteen_simulated_robots_each_give_their_run_alone(self):
        out = self.tmp / "fleet"
        evaluator = self.start_pipeline("0.3", out, schemes=SCHEMES, settings=PART,
                                        source_args=("--robots", str(ROBOTS)))
        self.assertEqual(evaluator.wait(300), 0, self.outputs())
        source = self.processes[0]
        self.assertEqual(source.wait(30), 0, source.output())
        self.assertIn(f"of {ROBOTS} robot(s)", source.output())
        self.assert_each_robot_as_alone(out)

    def start_scaled(self, out, instances, settings=PART, stage="hybrid", named=True):
        """The pipeline with one stage (the relocator, or `stage`) as `instances` instances
        sharing the robots (each ready once all are live); returns the evaluator and the
        instances by name. Not `named`: each is told only --members and names itself, as a
        compose replica does."""
        started = {}
        for p in self.plan(out, SCHEMES, None, ["change.ratio=0.3", *settings]):
            if p["name"] == stage:
                for name in instances:
                    started[name] = self.start_planned(
                        p, *(("--instance", name) if named else ()),
                        "--members", str(len(instances)), name=name)
                continue
            extra = {"source": ("--robots", str(ROBOTS)),
                     "evaluator": ("--timeout-s", "300")}.get(p["name"], ())
            started[p["name"]] = self.start_planned(p, *extra)
        return started["evaluator"], {name: started[name] for name in instances}

    def test_two_relocator_instances_share_the_robots_and_give_the_same_estimates(self):
        out = self.tmp / "scaled"
        evaluator, instances = self.start_scaled(out, ("hybrid-a", "hybrid-b"))
        self.assertEqual(evaluator.wait(300), 0, self.outputs())
        self.instances_share(instances)
        self.assert_each_robot_as_alone(out)

    def test_two_seif_instances_share_the_robots_and_give_the_same_estimates(self):
        out = self.tmp / "seif-scaled"
        evaluator, instances = self.start_scaled(out, ("seif-a", "seif-b"), stage="seif")
        self.assertEqual(evaluator.wait(300), 0, self.outputs())
        self.instances_share(instances)
        self.assert_each_robot_as_alone(out)

    def killed_mid_run_loses_no_viewpoint(self, stage, names, busy_line, named=True):
        """One of two `stage` instances (`names`) killed (SIGKILL) once the second says
        `busy_line`: its robots move to the first and every robot's record completes."""
        out = self.tmp / f"failover-{stage}"
        # The whole paper path (400 viewpoints a robot): the kill lands mid-run.
        evaluator, instances = self.start_scaled(out, names, settings=(), stage=stage,
                                                 named=named)
        instances[names[1]].wait_for_line(busy_line, 120)
        killed_at = time.monotonic()
        instances[names[1]].kill()
        instances[names[0]].wait_for_line(
            f"instances changed: {ROBOTS} of {ROBOTS} robots here", 30)
        served_after_s = time.monotonic() - killed_at
        self.assertEqual(evaluator.wait(300), 0, self.outputs())
        if not named:
            self.assertRegex(instances[names[0]].output(),
                             rf"instances of '{stage}': \S+-\d+, \S+-\d+")
        for robot in range(1, ROBOTS + 1):
            summary = self.read_json(out / f"robot-{robot}" / "summary.json")
            self.assertTrue(summary["complete"], (robot, summary))
            self.assertEqual(summary["truth_missing"], 0, (robot, summary))
            self.assertEqual(summary["schemes"]["hybrid"]["viewpoints"], 400, (robot, summary))
            self.assertEqual(summary["schemes"]["hybrid"]["missing"], 0, (robot, summary))
        print(f"\nfailover ({stage}): the killed instance's robots served again after "
              f"{served_after_s:.2f} s")

    def test_a_relocator_instance_killed_mid_run_loses_no_viewpoint(self):
        self.killed_mid_run_loses_no_viewpoint(
            "hybrid", ("hybrid-a", "hybrid-b"), "viewpoint 50:")

    def test_a_seif_instance_killed_mid_run_loses_no_viewpoint(self):
        # SEIF's state is not on any stream: the robots taken over start a new map (their
        # relocators see it as SEIF restarted), so the estimates differ from the run alone.
        self.killed_mid_run_loses_no_viewpoint("seif", ("seif-a", "seif-b"), "progress: robot")

    def test_a_detector_instance_killed_mid_run_loses_no_viewpoint(self):
        # Told --members alone, as compose replicas are: each names itself HOSTNAME-PID.
        self.killed_mid_run_loses_no_viewpoint(
            "landmark-detector", ("detector-a", "detector-b"), "progress: robot", named=False)

    def test_two_instances_of_one_name_are_logged_and_counted_and_the_run_completes(self):
        out = self.tmp / "twins"
        evaluator, instances = self.start_scaled(out, ("twin",))
        plan = [p for p in self.plan(out, SCHEMES, None, ["change.ratio=0.3", *PART])
                if p["name"] == "hybrid"][0]
        other = self.start_planned(plan, "--instance", "twin", name="twin-again")
        self.assertEqual(evaluator.wait(300), 0, self.outputs())
        for p in (instances["twin"], other):
            self.assertEqual(p.wait(30), 0, p.output())
        both = instances["twin"].output() + other.output()
        self.assertIn("another process runs as instance 'twin'", both)
        self.assertRegex(both, r"robots taken over, [1-9]\d* claimed by another instance too")

    def test_a_fleet_that_leaves_the_world_is_refused_naming_the_field(self):
        code, text = self.run_tool("sensor-simulator", "--robots", "100", "--expect", "nobody")
        self.assertEqual(code, 2, text)
        self.assertIn("fleet", text)
        self.assertIn("world.bounds", text)


    def test_a_robot_whose_source_stops_mid_run_ends_there_and_the_others_complete(self):
        stages = [self.start("landmark-detector", "--exit-when-done"),
                  self.start("seif", "--exit-when-done"),
                  self.start("ransac-relocator", "--scheme", "hybrid", "--exit-when-done",
                             name="hybrid")]
        out = self.tmp / "disappearing"
        stages.append(self.start("evaluator", "--schemes", *SCHEMES, "--out", out,
                                 "--timeout-s", "120"))
        script = self.tmp / "disappearing.script"
        script.write_text(disappearing_robot_script())
        inject = self.start("reloc-inject", "--script", script, "--timeout-s", "60")
        self.assertEqual(inject.wait(120), 0, self.outputs())
        for p in stages:
            self.assertEqual(p.wait(30), 0, f"{p.name}:\n{p.output()}")
            self.assertIn("robot 2: the source ended it after viewpoint 3 of 6", p.output())
        for robot, viewpoints in ((1, 6), (2, 3)):
            summary = self.read_json(out / f"robot-{robot}" / "summary.json")
            self.assertTrue(summary["complete"], (robot, summary))
            self.assertEqual(summary["viewpoints"], viewpoints, (robot, summary))
            self.assertEqual(summary["announced_viewpoints"], 6, (robot, summary))
            self.assertEqual(summary["schemes"]["hybrid"]["missing"], 0, (robot, summary))
        self.assertIn("ended by the source after viewpoint 3 of 6", stages[-1].output())


if __name__ == "__main__":
    unittest.main()
