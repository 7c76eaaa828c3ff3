"""Several hosts, for real: every stage in its own network namespace (a private 10.x subnet
behind a bridge, made by the test and removed after it, also on failure), talking UDP through
the discovery-server profile to a `fastdds discovery` server on a host of its own, and again
through the LAN profile's multicast discovery. The pipeline completes with the same estimates as
the in-process layout."""

import shutil
import unittest

import netns
from harness import DOMAIN, SCHEMES, PipelineTestCase, read_viewpoints, skip_unless

RATIO = "0.3"
HOSTS = ("discovery", "source", "landmark-detector", "seif", *SCHEMES, "evaluator")
WHY_NOT = netns.available() or (
    "fastdds (fastdds-tools) is not installed" if shutil.which("fast-discovery-server") is None else None)


@skip_unless(WHY_NOT)
class MultiHostTest(PipelineTestCase):

    def setUp(self):
        super().setUp()
        self.net = netns.TestNetwork(f"rl{DOMAIN}", HOSTS, f"10.231.{DOMAIN}")
        # Cleanups run after tearDown has killed the processes, also when setUp fails midway.
        self.addCleanup(self.net.destroy)
        self.net.create()

    def dds(self, host):
        return ["--dds-profile", "discovery-server",
                "--dds-discovery-server", f"{self.net.address('discovery')}:11811",
                "--dds-interface", self.net.address(host)]

    def test_one_stage_per_host_gives_the_same_estimates(self):
        self.start_discovery_server(self.net.address("discovery"),
                                    prefix=self.net.exec_prefix("discovery"))
        out = self.tmp / "multi"
        # Each stage's own address: start_pipeline passes one option list to all, so start here.
        evaluator = self.start_pipeline(
            RATIO, out, dds_per_stage={h: self.dds(h) for h in HOSTS},
            prefixes={h: self.net.exec_prefix(h) for h in HOSTS})
        self.assertEqual(evaluator.wait(240), 0, evaluator.output())
        self.assert_same_estimates(read_viewpoints(out / "viewpoints.csv"),
                                   self.in_process_estimates(RATIO))
        self.assert_crossed_the_network()

    def test_lan_profile_discovers_across_hosts_by_multicast(self):
        out = self.tmp / "lan"
        evaluator = self.start_pipeline(
            RATIO, out,
            dds_per_stage={h: ["--dds-profile", "lan", "--dds-interface", self.net.address(h)]
                           for h in HOSTS},
            prefixes={h: self.net.exec_prefix(h) for h in HOSTS})
        self.assertEqual(evaluator.wait(240), 0, evaluator.output())
        self.assert_same_estimates(read_viewpoints(out / "viewpoints.csv"),
                                   self.in_process_estimates(RATIO))
        self.assert_crossed_the_network()

    def assert_crossed_the_network(self):
        # The global map alone (about 3500 landmarks) and 400 scans are megabytes: they left the
        # simulator's host through its link, not through shared memory.
        sent = self.net.sent_bytes("source")
        self.assertGreater(sent, 1_000_000, f"the simulator's host sent only {sent} bytes")

    def test_the_network_is_removed(self):
        self.net.destroy()
        self.assertEqual(self.net.leftovers(), [])


if __name__ == "__main__":
    unittest.main()
