"""The soak test, CI's short copy (scripts/soak --long for the long one): a zig-zag path of
about 1300 viewpoints, one network namespace per stage over UDP (discovery-server profile);
every stage SIGKILLed and restarted at a random moment (the simulator with --resume, the
evaluator continuing its record from its journal), one host's link cut for 5 s, 10 % of one host's packets dropped for a while.
The pipeline completes; no viewpoint is missing from the evaluator's record (gaps by sequence
number); the hybrid relocates again after its restart and after SEIF's; the simulator's and
detector's resident memory stays flat; no shared-memory segment is left behind. The same with a
real robot as the source (MR.CLAM Dataset 6, robot 1's first 400 s; skipped without the data):
nothing missing (scripts/soak --mrclam R for whole robots)."""

import os
import unittest

import netns
import soak
from harness import DOMAIN, MRCLAM_DATASET6, PipelineTestCase, skip_unless

WHY_NOT = netns.available()
LEGS = int(os.environ.get("RELOC_SOAK_LEGS", "3"))
SEED = int(os.environ.get("RELOC_SOAK_SEED", "1"))


@skip_unless(WHY_NOT)
class SoakTest(PipelineTestCase):

    def soak(self, run, out):
        """Runs `run` into `out`, prints its report and checks what every soak must give: the
        pipeline completed, every scheme's record has every viewpoint and none missing, nothing
        left in /dev/shm or of the namespaces. Returns the report and its text."""
        self.addCleanup(run.net.destroy)
        r = run.run(out)
        text = soak.format_report(r)
        print(text)
        self.assertEqual(r["exit_code"], 0, text + "\n" + self.outputs())
        self.assertTrue(r["summary"]["complete"], text)
        for scheme, s in r["summary"]["schemes"].items():
            self.assertEqual(s["viewpoints"], r["viewpoints"], f"{scheme}\n{text}")
            self.assertEqual(s["missing"], 0, f"{scheme}\n{text}")
        self.assertEqual(r["shm_left"], [], text)
        self.assertEqual(run.net.leftovers(), [])
        return r, text

    def test_the_pipeline_survives_kills_a_cut_link_and_packet_loss(self):
        r, text = self.soak(soak.Soak(self, f"rs{DOMAIN}", f"10.233.{DOMAIN}", legs=LEGS,
                                      drops=[0.10], kills=1, cut_s=5, seed=SEED),
                            self.tmp / "out")
        # The record is whole although the evaluator that wrote it is not the first one.
        self.assertEqual(r["memory"]["evaluator"]["instances"], 2, text)
        hybrid = r["summary"]["schemes"]["hybrid"]
        self.assertLess(hybrid["goal_error_m"], 2.0, text)
        self.assertEqual(hybrid["final_state"], "relocated", text)
        # Stages whose state is bounded stay flat; SEIF and the relocators keep their whole
        # map by design.
        for stage in ("source", "landmark-detector"):
            self.assertLess(abs(r["memory"][stage]["growth_mb"]), 5.0, f"{stage}\n{text}")
        self.assertLess(r["memory"]["evaluator"]["growth_mb"], 20.0, text)
        # SEIF's map grows, but its writer no longer keeps thousands of local maps (it grew by
        # 15 MB over 300 viewpoints of this run when it did).
        self.assertLess(r["memory"]["seif"]["growth_mb"], 10.0, text)

    def test_a_real_robot_as_the_source_survives_kills_a_cut_link_and_packet_loss(self):
        # The dataset-player on MR.CLAM Dataset 6 (robot 1's first 400 s: about 500 viewpoints),
        # every stage killed and restarted once, a cut link and drops: nothing missing.
        if not (MRCLAM_DATASET6 / "Barcodes.dat").exists():
            self.skipTest(f"no MR.CLAM Dataset 6 at {MRCLAM_DATASET6}")
        r, text = self.soak(soak.Soak(self, f"rr{DOMAIN}", f"10.234.{DOMAIN}", legs=0,
                                      drops=[0.10], kills=1, cut_s=5, seed=SEED,
                                      scenario=soak.mrclam_scenario(1, duration_s=400)),
                            self.tmp / "out-mrclam")
        self.assertGreater(r["viewpoints"], 300, text)

if __name__ == "__main__":
    unittest.main()
