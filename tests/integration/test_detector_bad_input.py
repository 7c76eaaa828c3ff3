"""The landmark-detector against malformed input from a scripted source (reloc-inject): NaN and
infinite values, negative ranges, empty scans, a scan whose odometry never arrives, duplicated,
stale, out-of-order and other-run samples. Each is rejected, counted and logged; the detector
keeps running and every valid viewpoint gets its features."""

import math
import re
import unittest

from harness import PipelineTestCase

# Three landmarks seen from a robot driving straight along its x axis, 0.5 m per viewpoint.
def returns(seq):
    x = 0.5 * (seq - 1)
    out = []
    for lx, ly in ((4.0, 1.0), (5.0, -2.0), (7.0, 3.0)):
        dx, dy = lx - x, ly
        out.append(f"{math.hypot(dx, dy):.6f}:{math.atan2(dy, dx):.6f}")
    return " ".join(out)


SCRIPT = f"""
run 66 9
run 77 9
# the detector says it is ready once it knows the run and both its inputs are matched
wait-ack landmark-detector 0
odometry 1 0.5 0 0
scan 1 {returns(1)}
wait-ack landmark-detector 1
odometry 2 0.5 0 0
scan 2 {returns(2)} nan:0.2 5:inf -1:0.1 inf:-inf
wait-ack landmark-detector 2
# viewpoint 2 replayed and odometry 1 again (both stale: already processed), viewpoint 3 of the
# earlier run 66, then scan 3 twice before its odometry (a duplicate)
scan 2 {returns(2)}
odometry 1 0.5 0 0
scan 3 run=66 {returns(3)}
scan 3 {returns(3)}
scan 3 {returns(3)}
odometry 3 0.5 0 0
wait-ack landmark-detector 3
# viewpoint 5 before 4
odometry 5 0.5 0 0
scan 5 {returns(5)}
odometry 4 0.5 0 0
scan 4 {returns(4)}
wait-ack landmark-detector 5
# viewpoint 6: odometry never comes; after the pair timeout 6 is dropped and 7 goes on
scan 6 {returns(6)}
odometry 7 0.5 0 0
scan 7 {returns(7)}
wait-ack landmark-detector 7
# viewpoint 8: an empty scan
odometry 8 0.5 0 0
scan 8
wait-ack landmark-detector 8
odometry 9 0.5 0 0
scan 9 {returns(9)}
wait-ack landmark-detector 9
wait-features 9
"""


class DetectorBadInputTest(PipelineTestCase):

    def test_bad_input_is_rejected_counted_and_logged_and_no_valid_viewpoint_is_lost(self):
        script = self.tmp / "bad.script"
        script.write_text(SCRIPT)
        det = self.start("landmark-detector", "--exit-when-done")
        summary = self.tmp / "inject.json"
        inject = self.start("reloc-inject", "--script", script, "--summary", summary,
                            "--timeout-s", "60")
        self.assertEqual(inject.wait(120), 0, inject.output() + "\n--- detector:\n" + det.output())
        self.assertEqual(det.wait(30), 0, det.output())
        s = self.read_json(summary)
        # Every valid viewpoint has features (6 had no odometry and is dropped, by design).
        self.assertEqual(sorted(int(k) for k in s["features"]), [1, 2, 3, 4, 5, 7, 8, 9])
        self.assertEqual(s["acks"]["landmark-detector"], 9)
        # The first sightings (viewpoint 1) are held; later the three landmarks pass.
        self.assertEqual(s["features"]["1"], 0)
        self.assertEqual(s["features"]["2"], 3)
        self.assertEqual(s["features"]["3"], 3)
        self.assertEqual(s["features"]["8"], 0)
        out = det.output()
        final = det.wait_for_line("done:", 5)
        for expected in ("3 non-finite", "1 out of range", "1 empty scans",
                         "1 of another run", "2 reordered", "1 scans without odometry",
                         "8 viewpoints published"):
            self.assertIn(expected, final)
        # A replayed part is a duplicate while its viewpoint waits, stale once it was processed;
        # which one depends on timing, the rejection does not: scan 2, odometry 1, scan 3.
        duplicates = int(re.search(r"(\d+) duplicates", final).group(1))
        stale = int(re.search(r"(\d+) stale", final).group(1))
        self.assertEqual(duplicates + stale, 3, final)
        self.assertIn("scan seq 2: 4 invalid return(s) rejected", out)
        self.assertIn("odometry never arrived; scan dropped and tracks reset", out)
        self.assertIn("duplicate", out)
        self.assertIn("out of order", out)

    def test_a_new_runs_samples_that_come_before_its_run_info_are_kept(self):
        script = self.tmp / "early.script"
        script.write_text(f"""
run 77 3
wait-ack landmark-detector 0
odometry 1 0.5 0 0
scan 1 {returns(1)}
wait-ack landmark-detector 1
# run 88 begins; its first viewpoint is sent before its run_info
odometry 1 0.5 0 0 run=88
scan 1 run=88 {returns(1)}
run 88 3
odometry 2 0.5 0 0
scan 2 {returns(2)}
odometry 3 0.5 0 0
scan 3 {returns(3)}
wait-ack landmark-detector 3
wait-features 3
""")
        det = self.start("landmark-detector", "--exit-when-done")
        summary = self.tmp / "early.json"
        inject = self.start("reloc-inject", "--script", script, "--summary", summary,
                            "--timeout-s", "60")
        self.assertEqual(inject.wait(120), 0, inject.output() + "\n--- detector:\n" + det.output())
        self.assertEqual(det.wait(30), 0, det.output())
        s = self.read_json(summary)
        self.assertEqual(sorted(int(k) for k in s["features"]), [1, 2, 3])  # of run 88
        self.assertEqual(s["features"]["3"], 3)
        final = det.wait_for_line("done:", 5)
        self.assertIn("0 of another run", final)
        self.assertIn("0 samples of an unannounced run waiting", final)


if __name__ == "__main__":
    unittest.main()
