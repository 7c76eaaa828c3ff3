"""ransac-relocator against malformed input from a scripted source (reloc-inject publishing
run_info, global maps and local maps directly): no global map at first, an unusable map, fewer
than three features, a repeated and an earlier-run local map, a non-finite feature, a feature
that leaves the local map. Each is handled, counted and logged; the relocator keeps running and
every viewpoint gets its estimate with the right state."""

import unittest

from harness import PipelineTestCase

WAITING, NO_HYPOTHESIS = 0, 1

SCRIPT = """
run 66 6
run 77 6
# No global map yet: after --map-wait-s the relocator is ready anyway and says so in the state.
wait-ack hybrid 0
local-map 1 1:0:0 2:5:0 3:0:5
wait-estimate hybrid 1
# An unusable map (no area), then a usable one in two parts, the second first.
global-map 0 0 0 0
global-map -50 -50 50 50 part=1 parts=2 first=3 count=6 7:7 -20:3 12:-9
global-map -50 -50 50 50 part=0 parts=2 first=0 count=6 0:0 5:0 0:5
# DDS orders samples within a topic, not across topics: the map's parts must be in before the
# next local map for its state to be no-hypothesis (without this pause 1 run in 4 to 8 saw the
# local map first, and said waiting-for-map).
sleep 0.5
# Two features only: nothing to make a triple of.
local-map 2 1:0:0 2:5:0
wait-estimate hybrid 2
# Viewpoint 2 again, and viewpoint 3 of the earlier run.
local-map 2 1:0:0 2:5:0
local-map 3 run=66 1:0:0 2:5:0 3:0:5
# A non-finite feature.
local-map 3 1:nan:0 2:5:0 3:0:5 4:7:7
wait-estimate hybrid 3
# Feature 1 leaves the local map.
local-map 4 2:5:0 3:0:5 4:7:7
local-map 5 2:5:0 3:0:5 4:7:7 5:-20:3
local-map 6 2:5:0 3:0:5 4:7:7 5:-20:3 6:12:-9
wait-estimate hybrid 6
wait-ack hybrid 6
"""


class RelocatorBadInputTest(PipelineTestCase):

    def test_bad_input_is_handled_counted_and_logged(self):
        script = self.tmp / "bad.script"
        script.write_text(SCRIPT)
        relocator = self.start("ransac-relocator", "--scheme", "hybrid", "--map-wait-s", "1",
                               "--exit-when-done")
        summary = self.tmp / "inject.json"
        inject = self.start("reloc-inject", "--script", script, "--summary", summary,
                            "--timeout-s", "60")
        self.assertEqual(inject.wait(120), 0, inject.output() + "\n--- relocator:\n" +
                         relocator.output())
        self.assertEqual(relocator.wait(30), 0, relocator.output())
        states = {int(k): v for k, v in self.read_json(summary)["estimates"]["hybrid"].items()}
        self.assertEqual(sorted(states), [1, 2, 3, 4, 5, 6])
        self.assertEqual(states[1], WAITING)
        self.assertEqual(states[2], NO_HYPOTHESIS)
        self.assertNotEqual(states[6], WAITING)
        out = relocator.output()
        self.assertIn("no usable global map after", out)
        self.assertIn("global map refused", out)
        self.assertIn("global map whole: 6 landmarks", out)
        self.assertIn("local map 2: repeated or older", out)
        final = relocator.wait_for_line("done:", 5)
        for expected in ("6 estimates published", "1 of another run", "1 duplicates",
                         "1 non-finite features", "1 maps refused"):
            self.assertIn(expected, final)
        # Feature 3 is missing from viewpoint 2; feature 1 from 3 on (not finite, then gone).
        self.assertIn("2 vanished features", final)


if __name__ == "__main__":
    unittest.main()
