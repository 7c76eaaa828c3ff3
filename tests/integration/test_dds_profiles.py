"""The opt-in Fast DDS profiles (common/profiles): the whole pipeline over the discovery-server
profile (a `fastdds discovery` server on 127.0.0.1, every stage its client, UDP only) and over
the LAN profile (multicast discovery on one chosen interface, here the loopback) gives the same
estimates as the in-process layout; a profile missing its deployment value refuses to start."""

import shutil
import unittest

from harness import DOMAIN, PipelineTestCase, read_viewpoints

RATIO = "0.3"
# One server port per test domain, so that parallel test runs do not meet.
SERVER_PORT = 11811 + int(DOMAIN)


class DdsProfilesTest(PipelineTestCase):

    def run_and_compare(self, dds):
        out = self.tmp / "multi"
        evaluator = self.start_pipeline(RATIO, out, dds=dds)
        self.assertEqual(evaluator.wait(180), 0, evaluator.output())
        self.assert_same_estimates(read_viewpoints(out / "viewpoints.csv"),
                                   self.in_process_estimates(RATIO))

    def test_discovery_server_profile_gives_the_same_estimates(self):
        # fastdds-tools is one of scripts/setup's packages: its absence is a failure.
        self.assertIsNotNone(shutil.which("fast-discovery-server"), "fastdds (fastdds-tools) is not installed")
        self.start_discovery_server("127.0.0.1", SERVER_PORT)
        # On this machine's loopback only: UDP restricted to 127.0.0.1 (the network rule).
        self.run_and_compare(["--dds-profile", "discovery-server", "--dds-discovery-server",
                              f"127.0.0.1:{SERVER_PORT}", "--dds-interface", "127.0.0.1"])

    def test_lan_profile_on_a_chosen_interface_gives_the_same_estimates(self):
        self.run_and_compare(["--dds-profile", "lan", "--dds-interface", "127.0.0.1"])

    def test_a_profile_without_its_deployment_value_refuses_to_start(self):
        for profile, needle in (("lan", "needs the interface"),
                                ("discovery-server", "needs the discovery servers"),
                                ("peers", "needs the peers")):
            p = self.start("sensor-simulator", "--expect", "x", "--dds-profile", profile)
            self.assertEqual(p.wait(20), 2, p.output())
            self.assertIn(needle, p.output())
        p = self.start("sensor-simulator", "--expect", "x", "--dds-profile", "discovery-server",
                       "--dds-discovery-server", "not-a-locator")
        self.assertEqual(p.wait(20), 2, p.output())
        self.assertIn("cannot read the discovery servers", p.output())


if __name__ == "__main__":
    unittest.main()
