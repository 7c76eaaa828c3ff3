"""A flood cannot exhaust a stage's memory (reloc/node/qos.h: kStreamReaderLimit).

A peer (reloc-inject) floods the landmark-detector's scan topic with 20000 scans of 1000 returns
(16 kB each: 320 MB in all), first before any run_info (the detector does not take samples of a
run it does not know, so they pile up in its reader), then, once a run is announced, as samples of
another run (taken, kept up to 256 while that run may still be announced, then rejected). The
detector's resident memory, sampled all along, stays under its resident memory at start plus
RSS_BOUND_MB; afterwards the detector still processes the announced run's viewpoints.

The bound: the reader holds at most kStreamReaderLimit = 4096 samples (64 MB of these; Fast
DDS's payload pool keeps the buffers), one Take hands the node at most as many (64 MB more), the
run follower keeps 256 early samples per stream (4 MB): 132 MB, and RSS_BOUND_MB leaves room for
the allocator's slack (measured: +160 MB). With the reader limit of 10^6 samples it had before,
the detector held the whole flood: +778 MB."""

import re
import threading
import time
import unittest

from harness import PipelineTestCase

RSS_BOUND_MB = 224
FLOOD_SCANS = 20000
RETURNS = 1000

SCRIPT = f"""
# Before any run_info: the samples wait in the detector's reader, which is full at 4096.
flood {FLOOD_SCANS} {RETURNS} run=999 seconds=8
run 5 3
# A run is announced: scans of another (unannounced) run are taken and, past 256, rejected.
flood {FLOOD_SCANS} {RETURNS} run=4242 seconds=20
wait-ack landmark-detector 0
odometry 1 0.5 0 0
scan 1 2:0.1 3:0.2
odometry 2 0.5 0 0
scan 2 2:0.1 3:0.2
odometry 3 0.5 0 0
scan 3 2:0.1 3:0.2
wait-ack landmark-detector 3
"""


def rss_mb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    raise AssertionError(f"no VmRSS for {pid}")


class FloodTest(PipelineTestCase):

    def test_a_flooded_stage_stays_under_its_memory_bound_and_keeps_working(self):
        detector = self.start("landmark-detector", "--exit-when-done", "--pair-timeout-s", "1")
        detector.wait_for_line("landmark-detector 'landmark-detector'", 30)
        time.sleep(1.0)
        baseline = rss_mb(detector.proc.pid)
        peak = [baseline]
        stop = threading.Event()

        def sample():
            while not stop.is_set() and detector.proc.poll() is None:
                try:
                    peak[0] = max(peak[0], rss_mb(detector.proc.pid))
                except (FileNotFoundError, ProcessLookupError):
                    break
                time.sleep(0.05)

        sampler = threading.Thread(target=sample, daemon=True)
        sampler.start()
        script = self.tmp / "flood.script"
        script.write_text(SCRIPT)
        inject = self.start("reloc-inject", "--script", script, "--timeout-s", "60")
        code = inject.wait(150)
        stop.set()
        sampler.join(5)
        self.assertEqual(code, 0, inject.output() + "\n--- detector:\n" + detector.output())
        self.assertEqual(detector.wait(30), 0, detector.output())
        flooded = [int(n) for n in re.findall(r"flooded (\d+)", inject.output())]
        print(f"flood: baseline {baseline:.1f} MB, peak {peak[0]:.1f} MB, written {flooded}")
        # The first flood fills the reader and then waits (backpressure); the second goes
        # through the detector, which rejects it.
        self.assertGreaterEqual(flooded[0], 4096, flooded)
        self.assertEqual(flooded[1], FLOOD_SCANS, flooded)
        self.assertLess(peak[0] - baseline, RSS_BOUND_MB,
                        f"baseline {baseline:.1f} MB, peak {peak[0]:.1f} MB")
        final = detector.wait_for_line("done:", 5)
        self.assertIn("3 viewpoints published", final)
        self.assertRegex(final, r"[1-9]\d* of another run")

    def test_a_write_a_full_reader_never_acknowledges_fails_its_line_instead_of_hanging(self):
        # No run_info: the detector takes none of these, its reader fills, then the writer's
        # history; the next plain write can never complete.
        detector = self.start("landmark-detector", "--pair-timeout-s", "1")
        detector.wait_for_line("landmark-detector 'landmark-detector'", 30)
        script = self.tmp / "stall.script"
        script.write_text(f"flood {FLOOD_SCANS} {RETURNS} run=999 seconds=4\n"
                          f"scan 1 run=999 fill={RETURNS}\n")
        inject = self.start("reloc-inject", "--script", script, "--timeout-s", "3")
        self.assertEqual(inject.wait(60), 1, inject.output())
        self.assertIn("script line 2: write failed, or its history stayed full for --timeout-s",
                      inject.output())


if __name__ == "__main__":
    unittest.main()
