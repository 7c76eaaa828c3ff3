"""Stages killed (SIGKILL) mid-run and restarted, on loopback in lockstep, over UDP only
(harness.RESTART_PROFILE: the shared-memory transport does not always rematch a restarted
participant in Fast DDS 2.9):
- a simulator restarted with --resume continues the run its consumers are on: the estimates are
  identical, viewpoint by viewpoint, to the in-process run (nothing lost, nothing different),
  also with four viewpoints in flight (timing.lockstep_window);
- a restarted detector rebuilds its tracks from the scans its readers' history still holds;
- a restarted SEIF starts a new local map (new map id): the relocators start over with it and
  relocate again; the evaluator's record has every viewpoint;
- a restarted evaluator continues its record from its journal: nothing it acknowledged is lost,
  and the record equals the in-process run's."""

import signal
import time
import unittest

from harness import (RESTART_DELAY_S, SCHEMES, PipelineTestCase, read_viewpoints,
                     restart_profile)

RATIO = "0.3"


class FaultsTest(PipelineTestCase):

    def setUp(self):
        super().setUp()
        restart_profile(self)

    # Beyond the plan: a source that resumes its consumers' run, an evaluator that gives up.
    EXTRA = {"source": ("--resume", "--resume-wait-s", "2"), "evaluator": ("--timeout-s", "150")}

    def start_all(self, out, schemes=SCHEMES, settings=()):
        """The default pipeline (reloc-plan) at RATIO with `settings`; returns {name: process},
        the evaluator and a function that starts a process of the plan again under another
        name."""
        plan = {p["name"]: p
                for p in self.plan(out, schemes, settings=[f"change.ratio={RATIO}", *settings])}

        def restart(name, new_name):
            return self.start_planned(plan[name], *self.EXTRA.get(name, ()), name=new_name)

        stages = {name: self.start_planned(p, *self.EXTRA.get(name, ()))
                  for name, p in plan.items()}
        self.evaluator = stages["evaluator"]
        return stages, self.evaluator, restart

    def kill_at(self, stages, target, seq):
        """SIGKILLs stages[target] while the pipeline waits on a stopped evaluator after
        viewpoint `seq` (so no viewpoint is half published), then lets the evaluator go on."""
        stages["source"].wait_for_line(f"viewpoint {seq}/400 published", 60)
        self.evaluator.signal(signal.SIGSTOP)
        time.sleep(0.5)  # everyone else settles on the viewpoint the evaluator holds up
        stages[target].signal(signal.SIGKILL)
        stages[target].wait(10)
        time.sleep(RESTART_DELAY_S)
        self.evaluator.signal(signal.SIGCONT)

    def test_a_killed_simulator_resumes_the_run_and_nothing_differs(self):
        self.simulator_resumes()

    def test_with_four_viewpoints_in_flight_too(self):
        # The consumers are up to four viewpoints apart when the source dies: those ahead drop
        # what the resumed source publishes again.
        self.simulator_resumes(("timing.lockstep_window=4",))

    def simulator_resumes(self, settings=()):
        out = self.tmp / "multi"
        stages, evaluator, restart = self.start_all(out, settings=settings)
        self.kill_at(stages, "source", 150)
        second = restart("source", "source-2")
        self.assertEqual(evaluator.wait(180), 0, self.outputs())
        self.assertEqual(second.wait(30), 0, second.output())
        second.wait_for_line("continues after viewpoint", 1)
        self.assert_same_estimates(read_viewpoints(out / "viewpoints.csv"),
                                   self.in_process_estimates(RATIO))

    def test_a_killed_detector_restarts_and_the_run_completes(self):
        out = self.tmp / "multi"
        stages, evaluator, restart = self.start_all(out, ("hybrid",))
        self.kill_at(stages, "landmark-detector", 100)
        restart("landmark-detector", "landmark-detector-2")
        self.assertEqual(evaluator.wait(180), 0, self.outputs())
        summary = self.read_json(out / "summary.json")
        self.assertLess(summary["schemes"]["hybrid"]["goal_error_m"], 2.0, summary)

    def test_a_killed_seif_restarts_a_new_map_and_the_relocator_starts_over(self):
        out = self.tmp / "multi"
        stages, evaluator, restart = self.start_all(out, ("hybrid",))
        self.kill_at(stages, "seif", 150)
        restart("seif", "seif-2")
        self.assertEqual(evaluator.wait(180), 0, self.outputs())
        stages["hybrid"].wait_for_line("relocation starts over", 1)
        summary = self.read_json(out / "summary.json")
        hybrid = summary["schemes"]["hybrid"]
        self.assertEqual(hybrid["missing"], 0, summary)
        self.assertLess(hybrid["goal_error_m"], 2.0, summary)

    def test_a_killed_evaluator_continues_its_record_from_its_journal(self):
        out = self.tmp / "multi"
        stages, evaluator, restart = self.start_all(out)
        stages["source"].wait_for_line("viewpoint 150/400 published", 60)
        evaluator.signal(signal.SIGKILL)  # at any moment: it is the last consumer
        evaluator.wait(10)
        self.assertFalse((out / "viewpoints.csv").exists())
        time.sleep(RESTART_DELAY_S)
        second = restart("evaluator", "evaluator-2")
        self.assertEqual(second.wait(180), 0, self.outputs())
        second.wait_for_line("from its journal", 1)
        self.assert_same_estimates(read_viewpoints(out / "viewpoints.csv"),
                                   self.in_process_estimates(RATIO))


if __name__ == "__main__":
    unittest.main()
