"""scripts/bench-floor: ddsperf (Cyclone DDS on its loopback-only configuration), Fast DDS alone
(dds-echo-bare in its three forms) and dds-ping, on both local profiles, measured in one run, with
the ratios to ddsperf. Pins that every row is measured (the tools and the Cyclone configuration
work) and that dds-echo-bare refuses bad input; the suite runs under loopback-guard, which sees
whether ddsperf kept to loopback. Figures are the benchmark's, not asserted here."""

import json
import shutil
import subprocess
import unittest

from harness import BIN_DIR, DOMAIN, SOURCE_DIR, PipelineTestCase, skip_unless

FLOOR = SOURCE_DIR / "scripts" / "bench-floor"
WHY_NOT = (None if shutil.which("ddsperf")
           else "ddsperf missing (cyclonedds-tools, which scripts/setup installs)")


@skip_unless(WHY_NOT)
class DdsFloorTest(PipelineTestCase):

    def test_every_row_is_measured_beside_the_floor(self):
        out = self.tmp / "floor.json"
        env = {"RELOC_BUILD_DIR": str(BIN_DIR.parent), "PATH": "/usr/bin:/bin"}
        done = subprocess.run([str(FLOOR), "--count", "200", "--domain", str(DOMAIN),
                               "--json", str(out)],
                              capture_output=True, text=True, timeout=180, env=env)
        self.assertEqual(done.returncode, 0, done.stdout + done.stderr)
        result = json.loads(out.read_text())
        self.assertGreater(result["ddsperf"]["p50_us"], 0)
        for profile in ("localhost", "localhost-udp"):
            for row in ("bare-waitset", "bare-listener", "bare-listener-best-effort",
                        "dds-ping", "dds-ping-async"):
                figures = result[f"{row}-{profile}"]
                self.assertGreater(figures["p50_us"], 0, row)
                self.assertGreater(figures["p99_ratio"], 0, row)
        self.assertIn("ddsperf (Cyclone DDS, the floor)", done.stdout)


class DdsEchoBareTest(PipelineTestCase):

    def test_bad_input_exits_2(self):
        code, text = self.run_tool("dds-echo-bare", "--role", "neither")
        self.assertEqual(code, 2, text)
        code, text = self.run_tool("dds-echo-bare", "--role", "ping", "--dds-profile",
                                   str(self.tmp / "missing.xml"))
        self.assertEqual(code, 2, text)
        self.assertIn("cannot load DDS profile file", text)


if __name__ == "__main__":
    unittest.main()
