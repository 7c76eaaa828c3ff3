"""Multi-process latency and throughput on loopback (scripts/bench-pipeline prints the same):
the pipeline with a topic-monitor recording every sample's delivery latency per topic, in
lockstep (one viewpoint in flight) and in free mode (as fast as it goes). Figures are printed,
not asserted against a time (the machines are shared); what is asserted: every topic measured
for every viewpoint, free mode completes with nothing missing, latencies are positive."""

import unittest

from harness import PipelineTestCase

TOPICS = ("odometry", "scan", "ground_truth", "features", "local_map", "estimate")


class ThroughputTest(PipelineTestCase):

    def test_dds_ping_measures_every_size_on_both_loopback_profiles(self):
        for profile in ("localhost", "localhost-udp"):
            json_path = self.tmp / f"ping-{profile}.json"
            pong = self.start("dds-ping", "--role", "pong", "--dds-profile", profile,
                              name=f"pong-{profile}")
            ping = self.start("dds-ping", "--role", "ping", "--dds-profile", profile, "--count",
                              "50", "--warmup", "5", "--sizes", "64,16384", "--json", json_path,
                              name=f"ping-{profile}")
            self.assertEqual(ping.wait(60), 0, self.outputs())
            self.assertEqual(pong.wait(10), 0, pong.output())  # leaves once ping is gone
            result = self.read_json(json_path)
            print(profile, ping.output())
            self.assertEqual([s["bytes"] for s in result["sizes"]], [64, 16384])
            for s in result["sizes"]:
                self.assertEqual(s["samples"], 50)
                self.assertGreater(s["p50_us"], 0)
                self.assertLessEqual(s["p50_us"], s["p99_us"])
                self.assertLessEqual(s["p99_us"], s["max_us"])

    def run_mode(self, mode):
        summary = self.tmp / f"{mode}.json"
        self.start("landmark-detector", "--exit-when-done", "--log-level", "warn")
        self.start("seif", "--exit-when-done", "--log-level", "warn")
        self.start("ransac-relocator", "--scheme", "hybrid", "--exit-when-done", "--log-level",
                   "warn")
        mon = self.start("topic-monitor", "--name", "monitor", "--features", "--local-map",
                         "--estimates", "hybrid", "--timeout-s", "150", "--summary", summary,
                         *(["--ack"] if mode == "lockstep" else []))
        if mode == "lockstep":
            self.start("sensor-simulator", "--expect", "landmark-detector,seif,hybrid,monitor")
        else:
            # The stages start together (their ready acks): a relocator whose local-map reader
            # matched seif after seif's 8-map history had passed lost the first local maps.
            self.start("sensor-simulator", "--mode", "free", "--expect",
                       "landmark-detector,seif,hybrid", "--wait-readers", "2",
                       "--wait-truth-readers", "1")
        self.assertEqual(mon.wait(180), 0, self.outputs())
        for p in self.processes:
            p.wait(30)
        self.processes.clear()
        s = self.read_json(summary)
        self.assertTrue(s["complete"], s)
        print(f"{mode}: {s['viewpoints_complete'] / s['elapsed_s']:.1f} viewpoints/s "
              "(from the monitor's start)")
        for topic in TOPICS:
            latency = s["latency_us"][topic]
            self.assertGreaterEqual(latency["count"], 400, f"{mode} {topic}")
            self.assertGreater(latency["p50"], 0, f"{mode} {topic}")
            self.assertGreaterEqual(latency["p99"], latency["p50"], f"{mode} {topic}")
            print(f"{mode} {topic}: p50 {latency['p50']:.0f} us, p99 {latency['p99']:.0f} us")
        return s

    def test_lockstep_and_free_mode_latency_per_topic(self):
        self.run_mode("lockstep")
        free = self.run_mode("free")
        for book in ("odometry", "scan", "ground_truth", "features", "local_map"):
            self.assertEqual(free[book]["missing"], 0, book)
        self.assertEqual(free["estimates"]["hybrid"]["stream"]["missing"], 0)


if __name__ == "__main__":
    unittest.main()
