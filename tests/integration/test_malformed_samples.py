"""Malformed samples on every topic, then a valid run on the same processes.

The stages (landmark-detector, seif, ransac-relocator, evaluator) run as for a real run. A test
participant (reloc-inject) first plays a run of its own in which every topic carries samples with
NaN and infinite values, empty and oversized sequences (over reloc/node/sample_limits.h), seq 0,
huge seqs, repeated and out-of-order seqs, samples of another run and of a robot the run does not
have, and global maps of no area, of zero landmarks, with non-finite landmarks and oversized. Every stage keeps running, logs what
it rejected and counts it (the counts are logged when the run is replaced and at the end).

Then the simulator plays a real run while a second injector, on that very run, publishes samples
whose seq is no viewpoint of it (0, huge), samples of the earlier run, acknowledgements of
viewpoints beyond the run's last and estimates with a non-finite pose. The run gives the in-process
estimates viewpoint by viewpoint, and every stage counts what it turned away."""

import re
import unittest

from harness import PipelineTestCase, read_viewpoints

SCHEMES = ("hybrid",)
HUGE = 18446744073709551615  # 2^64 - 1
HALF = 9223372036854775808  # 2^63

JUNK_RUN = f"""
run 444 40
run 555 40
wait-ack landmark-detector 0
wait-ack seif 0
wait-ack evaluator 0
# The relocator is ready without a map after --map-wait-s; then global maps: no area, zero
# landmarks, non-finite landmarks, a part of more landmarks than allowed, a part beyond its
# count, parts that overlap (the second starts the map again) and leave a landmark uncovered.
wait-ack hybrid 0
global-map 0 0 0 0
global-map -50 -50 50 50
global-map -50 -50 50 50 nan:0 5:0 0:5 inf:inf
global-map -50 -50 50 50 fill=65537
# Those four are part 0 of their maps: the keyed topic keeps the last 4 of each part, so the
# relocator takes them before more of part 0 come.
sleep 1
global-map -50 -50 50 50 part=2 parts=2 0:0
global-map -50 -50 50 50 part=0 parts=2 first=0 count=5 0:0 5:0 0:5
global-map -50 -50 50 50 part=1 parts=2 first=2 count=5 7:7 1:1
global-map -50 -50 50 50 part=0 parts=2 first=0 count=5 0:0 5:0
# Odometry and scans (for the detector): NaN and infinite values, an empty and an oversized
# scan, seq 0, huge seqs, viewpoint 5 before 4, a repeated scan, another run's odometry.
odometry 1 nan 0 0
scan 1 nan:0 inf:0.1 3:-inf 4:0.2
odometry 2 inf 0 0
scan 2
odometry 3 0.5 0 0
scan 3 fill=65537
odometry 0 0.5 0 0
scan 0 2:0.1
odometry {HUGE} 0.5 0 0
scan {HALF} 2:0.1
odometry 5 0.5 0 0
scan 5 2:0.1 3:0.2
odometry 4 0.5 0 0
scan 4 2:0.1 3:0.2
scan 4 2:0.1 3:0.2
odometry 6 0.5 0 0 run=444
odometry 6 0.5 0 0 robot=9
scan 6 robot=9 2:0.1
wait-ack landmark-detector 5
# Features (for seif), on viewpoints the detector does not publish: NaN and infinite returns,
# an oversized one, seq 0 and a huge seq.
odometry 6 0.5 0 0
features 6 nan:0 2:inf 3:0.1
odometry 7 0.5 0 0
features 7 fill=65537
features 0 2:0.1
features {HUGE} 2:0.1
features 8 robot=9 2:0.1
wait-ack seif 6
# Local maps (for the relocator), after the ones seif publishes: a non-finite feature, an empty
# map, an oversized one, seq 0, a huge seq, a repeat.
local-map 20 1:nan:0 2:5:0 3:0:5 4:7:7
local-map 21
local-map 22 fill=1048577
local-map 0 1:0:0 2:5:0 3:0:5
local-map {HUGE} 1:0:0 2:5:0 3:0:5
local-map 23 1:0:0 2:5:0 3:0:5
local-map 23 1:0:0 2:5:0 3:0:5
local-map 24 robot=9 1:0:0 2:5:0 3:0:5
wait-estimate hybrid 23
# Ground truth and estimates (for the evaluator): non-finite poses, oversized, huge seqs, a
# scheme it was not asked for.
truth 1 nan 0 0
truth 2 0 0 0 fill=65537
truth {HUGE} 0 0 0
truth 3 inf 0 0
estimate hybrid 30 nan 0 0
estimate hybrid 31 0 0 0 groups=5000
estimate hybrid {HUGE} 0 0 0
estimate intruder 32 0 0 0
truth 4 0 0 0 robot=9
estimate hybrid 33 0 0 0 robot=9
sleep 1
"""

IN_THE_REAL_RUN = f"""
# Every stage's reader matched first (the injector's own readers of features, local maps and
# estimates count too), so that the junk arrives while the (short) run goes on.
wait-matched odometry 2
wait-matched scan 1
wait-matched features 2
wait-matched local_map 2
wait-matched ground_truth 1
wait-matched estimate 2
wait-matched ack 1
adopt-run
ack landmark-detector {HUGE}
ack seif 1000000
odometry 0 0.5 0 0
odometry {HUGE} 0.5 0 0
scan {HALF} 2:0.1
scan 5 2:0.1 run=555
features {HUGE} 2:0.1
local-map {HUGE} 1:0:0 2:5:0 3:0:5
local-map 0 1:0:0 2:5:0 3:0:5
truth {HUGE} 0 0 0
estimate hybrid {HUGE} 0 0 0
estimate hybrid 0 nan nan nan
sleep 2
"""


def last_line(process, needle):
    """The last output line of `process` containing `needle`."""
    lines = [line for line in process.output().splitlines() if needle in line]
    assert lines, f"{process.name}: no line containing {needle!r}:\n{process.output()}"
    return lines[-1]


def counts(line):
    """'N what' pairs of a stage's stats line, as {what: N} (the first number of each phrase)."""
    return {m.group(2).strip(): int(m.group(1))
            for m in re.finditer(r"(\d+) ([a-z][a-z -]*)", line)}


class MalformedSamplesTest(PipelineTestCase):

    def test_every_stage_survives_malformed_samples_and_the_next_run_is_right(self):
        stages = {
            "landmark-detector": self.start("landmark-detector", "--exit-when-done",
                                            "--pair-timeout-s", "1"),
            "seif": self.start("seif", "--exit-when-done", "--pair-timeout-s", "1"),
            "hybrid": self.start("ransac-relocator", "--scheme", "hybrid", "--map-wait-s", "1",
                                 "--exit-when-done", name="hybrid"),
        }
        out = self.tmp / "record"
        evaluator = self.start("evaluator", "--schemes", *SCHEMES, "--out", out,
                               "--timeout-s", "200")
        stages["evaluator"] = evaluator

        junk = self.tmp / "junk.script"
        junk.write_text(JUNK_RUN)
        inject = self.start("reloc-inject", "--script", junk, "--timeout-s", "60",
                            name="inject-junk")
        self.assertEqual(inject.wait(150), 0, self.outputs())
        for name, p in stages.items():
            self.assertIsNone(p.proc.poll(), f"{name} stopped:\n{p.output()}")

        detector = stages["landmark-detector"].output()
        self.assertIn("invalid return(s) rejected", detector)
        self.assertIn("scan seq 3 rejected: returns holds 65537 (at most 65536)", detector)
        self.assertRegex(detector, r"seq (0|18446744073709551615|9223372036854775808) rejected: "
                                   r"robot 1 of run 000000000000022b has viewpoints 1 to 40")
        self.assertIn("seq 6 rejected: run 000000000000022b has no robot 9", detector)
        self.assertIn("out of order", detector)
        seif = stages["seif"].output()
        self.assertIn("features seq 7 rejected: returns holds 65537", seif)
        relocator = stages["hybrid"].output()
        self.assertIn("global map refused", relocator)
        self.assertIn("global map part refused: landmarks holds 65537 (at most 65536)", relocator)
        self.assertIn("local_map seq 22 rejected: features holds 1048577", relocator)
        self.assertIn("local map 23: repeated or older", relocator)
        # The oversized truth is a large fragmented sample: under a full suite's load it can be
        # taken after the script's last line (once in a fresh-clone suite); wait for its line.
        evaluator.wait_for_line("ground_truth seq 2 rejected", 30)
        ev = evaluator.output()
        self.assertIn("non-finite pose rejected", ev)
        self.assertIn("valid with a non-finite pose, rejected", ev)
        self.assertIn("ground_truth seq 2 rejected: returns holds 65537", ev)
        self.assertIn("estimates of 'intruder': not asked for", ev)

        # The real run, on the same processes, with junk inside it.
        expect = []
        for name in ("landmark-detector", "seif", "evaluator", *SCHEMES):
            expect += ["--expect", name]
        # The second injector's writers are matched before the run starts, so that its junk
        # arrives while the (short) run goes on.
        inside = self.tmp / "inside.script"
        inside.write_text(IN_THE_REAL_RUN)
        inject2 = self.start("reloc-inject", "--script", inside, "--timeout-s", "60",
                             name="inject-inside")
        inject2.wait_for_line("matched ack", 60)
        simulator = self.start("sensor-simulator", "--change-ratio", "0.3", *expect)
        self.assertEqual(evaluator.wait(200), 0, self.outputs())
        self.assertEqual(inject2.wait(30), 0, inject2.output())
        self.assertEqual(simulator.wait(30), 0, simulator.output())
        for name, p in stages.items():
            self.assertEqual(p.wait(30), 0, f"{name}:\n{p.output()}")
        self.assert_same_estimates(read_viewpoints(out / "viewpoints.csv"),
                                   self.in_process_estimates("0.3", SCHEMES), SCHEMES)

        # What each stage counted of the junk run (logged when the real run replaced it) and of
        # the junk inside the real run (the final line).
        det_junk = counts(last_line(stages["landmark-detector"], "run replaced:"))
        self.assertGreaterEqual(det_junk["non-finite"], 3, det_junk)
        self.assertGreaterEqual(det_junk["empty scans"], 1, det_junk)
        self.assertGreaterEqual(det_junk["oversized"], 1, det_junk)
        self.assertGreaterEqual(det_junk["with a seq outside the run"], 3, det_junk)
        self.assertGreaterEqual(det_junk["of another run"], 1, det_junk)
        self.assertGreaterEqual(det_junk["of a robot not in the run"], 2, det_junk)
        self.assertGreaterEqual(det_junk["reordered"], 1, det_junk)
        seif_junk = counts(last_line(stages["seif"], "run replaced:"))
        self.assertGreaterEqual(seif_junk["oversized"], 1, seif_junk)
        self.assertGreaterEqual(seif_junk["with a seq outside the run"], 2, seif_junk)
        self.assertGreaterEqual(seif_junk["of a robot not in the run"], 1, seif_junk)
        reloc_junk = counts(last_line(stages["hybrid"], "run replaced:"))
        self.assertGreaterEqual(reloc_junk["maps refused"], 3, reloc_junk)
        self.assertGreaterEqual(reloc_junk["map parts refused"], 3, reloc_junk)
        self.assertGreaterEqual(reloc_junk["oversized"], 1, reloc_junk)
        self.assertGreaterEqual(reloc_junk["with a seq outside the run"], 2, reloc_junk)
        self.assertGreaterEqual(reloc_junk["non-finite features"], 1, reloc_junk)
        self.assertGreaterEqual(reloc_junk["of a robot not in the run"], 1, reloc_junk)
        ev_junk = counts(last_line(evaluator, "run replaced: rejected:"))
        self.assertGreaterEqual(ev_junk["non-finite truths"], 2, ev_junk)
        self.assertGreaterEqual(ev_junk["valid estimates with a non-finite pose"], 1, ev_junk)
        self.assertGreaterEqual(ev_junk["estimates of schemes not asked for"], 1, ev_junk)
        self.assertGreaterEqual(ev_junk["oversized"], 2, ev_junk)
        self.assertGreaterEqual(ev_junk["of a robot not in the run"], 2, ev_junk)

        # The counts go on over runs: the real run's own are the difference.
        outside = "with a seq outside the run"
        for name, junk, inside in (("landmark-detector", det_junk, 3), ("seif", seif_junk, 3),
                                   ("hybrid", reloc_junk, 2)):
            final = counts(last_line(stages[name], "done:"))
            self.assertEqual(final[outside] - junk[outside], inside, f"{name}: {final}")
        ev_final = counts(last_line(evaluator, "summary: rejected:"))
        self.assertEqual(ev_final[outside] - ev_junk[outside], 3, ev_final)
        sim_final = last_line(simulator, "done:")
        self.assertIn("2 beyond the run's last viewpoint", sim_final)


if __name__ == "__main__":
    unittest.main()
