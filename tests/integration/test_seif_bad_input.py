"""seif against malformed input from a scripted source (reloc-inject publishing odometry and
features directly): non-finite and too-short returns, an empty feature set, features whose
odometry never arrives, duplicated/stale, out-of-order and earlier-run samples. Each is rejected,
counted and logged; seif keeps running and every viewpoint gets its local map (one whose
odometry never came is predicted with the lost-step noise and observes nothing)."""

import re
import unittest

from harness import PipelineTestCase
from test_detector_bad_input import returns

SCRIPT = f"""
run 66 8
run 77 8
wait-ack seif 0
odometry 1 0.5 0 0
features 1 {returns(1)}
wait-ack seif 1
odometry 2 0.5 0 0
features 2 {returns(2)} nan:0.2 5:inf 0.0001:0.3
wait-ack seif 2
# viewpoint 2 replayed (stale), viewpoint 3 of the earlier run 66
features 2 {returns(2)}
features 3 run=66 {returns(3)}
odometry 3 0.5 0 0
features 3 {returns(3)}
wait-ack seif 3
# viewpoint 5 before 4
odometry 5 0.5 0 0
features 5 {returns(5)}
odometry 4 0.5 0 0
features 4 {returns(4)}
wait-ack seif 5
# viewpoint 6: its odometry never comes
features 6 {returns(6)}
odometry 7 0.5 0 0
features 7 {returns(7)}
wait-ack seif 7
# viewpoint 8: nothing static was seen
odometry 8 0.5 0 0
features 8
wait-ack seif 8
wait-local-map 8
"""


class SeifBadInputTest(PipelineTestCase):

    def test_bad_input_is_rejected_counted_and_logged_and_no_valid_viewpoint_is_lost(self):
        script = self.tmp / "bad.script"
        script.write_text(SCRIPT)
        seif = self.start("seif", "--exit-when-done")
        summary = self.tmp / "inject.json"
        inject = self.start("reloc-inject", "--script", script, "--summary", summary,
                            "--timeout-s", "60")
        self.assertEqual(inject.wait(120), 0, inject.output() + "\n--- seif:\n" + seif.output())
        self.assertEqual(seif.wait(30), 0, seif.output())
        s = self.read_json(summary)
        self.assertEqual(sorted(int(k) for k in s["local_maps"]), [1, 2, 3, 4, 5, 6, 7, 8])
        self.assertEqual(s["acks"]["seif"], 8)
        # Landmarks need a second sighting: none after viewpoint 1, all three after 2.
        self.assertEqual(s["local_maps"]["1"], 0)
        self.assertEqual(s["local_maps"]["8"], 3)
        final = seif.wait_for_line("done:", 5)
        for expected in ("8 local maps published", "1 lost steps", "rejected: 3 returns", "1 of another run",
                         "2 reordered", "1 features without odometry"):
            self.assertIn(expected, final)
        duplicates = int(re.search(r"(\d+) duplicates", final).group(1))
        stale = int(re.search(r"(\d+) stale", final).group(1))
        self.assertEqual(duplicates + stale, 1, final)
        self.assertIn("odometry never arrived; its features are dropped and the last step is "
                      "predicted again", seif.output())


if __name__ == "__main__":
    unittest.main()
