"""SIGINT and SIGTERM stop every service cleanly: prompt exit, no crash, and no Fast DDS
shared-memory segment left behind in /dev/shm."""

import os
import signal
import unittest
import unittest.mock

from harness import PipelineTestCase


def shm_files():
    return {f for f in os.listdir("/dev/shm") if "fastrtps" in f}


class ShutdownTest(PipelineTestCase):

    def setUp(self):
        super().setUp()
        # The shared-memory profile (opt-in since the default is UDP only): what is checked is
        # that a clean stop removes its segments.
        patch = unittest.mock.patch.dict(os.environ, {"RELOC_DDS_PROFILE": "localhost"})
        patch.start()
        self.addCleanup(patch.stop)

    def check_clean_stop(self, sig):
        before = shm_files()
        sim = self.start("sensor-simulator", "--expect", "never-comes")
        mon = self.start("topic-monitor", "--name", "watcher", "--timeout-s", "120")
        sim.wait_for_line("lockstep: waiting for consumers", 60)
        mon.wait_for_line("global map:", 60)
        self.assertTrue(shm_files() - before, "the run should use shared memory")
        sim.signal(sig)
        mon.signal(sig)
        sim_code = sim.wait(20)
        mon_code = mon.wait(20)
        # 1: stopped before the run was complete (not a crash: no negative, signal-caused status).
        self.assertEqual(sim_code, 1, sim.output())
        self.assertEqual(mon_code, 1, mon.output())
        self.assertIn("stopped", sim.output())
        self.assertEqual(shm_files() - before, set(), "shared-memory segments left behind")

    def test_sigint_stops_cleanly(self):
        self.check_clean_stop(signal.SIGINT)

    def test_sigterm_stops_cleanly(self):
        self.check_clean_stop(signal.SIGTERM)


if __name__ == "__main__":
    unittest.main()
