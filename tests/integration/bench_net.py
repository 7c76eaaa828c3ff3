"""Latency per topic across hosts, with and without packet loss, for two writer heartbeat
periods (scripts/bench-pipeline --net): the pipeline in lockstep, one network namespace per stage
(discovery-server profile over UDP, netns.py), a topic-monitor on a host of its own; packets of
the simulator's host dropped at random (iptables statistic) at the given share."""

import json
import os
import sys
import unittest

import netns
from harness import PipelineTestCase

STAGES = ("source", "landmark-detector", "seif", "hybrid", "monitor")  # the plan's names
HOSTS = ("discovery", *STAGES)


class NetBench(PipelineTestCase):
    def runTest(self):
        results = []
        for heartbeat_ms in (100, 3000):
            for drop in (0.0, 0.1):
                results.append(self.measure(heartbeat_ms, drop))
        print(json.dumps(results, indent=1))
        print("heartbeat  drop  topic         p50 us    p99 us")
        for r in results:
            for topic, l in sorted(r["latency_us"].items()):
                print(f"{r['heartbeat_ms']:>7} ms  {r['drop']:.0%}  {topic:<12} "
                      f"{l['p50']:>8.0f}  {l['p99']:>8.0f}")
            print(f"{r['heartbeat_ms']:>7} ms  {r['drop']:.0%}  {r['viewpoints']} viewpoints in "
                  f"{r['elapsed_s']:.0f} s{'' if r['complete'] else ' (did not finish)'}")

    def measure(self, heartbeat_ms, drop):
        net = netns.TestNetwork("rbn", HOSTS, "10.235.1")
        self.addCleanup(net.destroy)
        net.create()
        self.start_discovery_server(net.address("discovery"), prefix=net.exec_prefix("discovery"))
        os.environ["RELOC_DDS_HEARTBEAT_MS"] = str(heartbeat_ms)
        try:
            def dds(host):
                return ("--dds-profile", "discovery-server",
                        "--dds-discovery-server", f"{net.address('discovery')}:11811",
                        "--dds-interface", net.address(host))
            summary = self.tmp / f"hb{heartbeat_ms}-drop{drop}.json"
            # The pipeline description without the evaluator, one relocator (reloc-plan).
            plan = self.plan(self.tmp, ("hybrid",), without=("evaluator",))
            source = next(p for p in plan if p["name"] == "source")
            for p in plan:
                if p is not source:
                    self.start_planned(p, "--log-level", "warn", dds=dds(p["name"]),
                                       prefix=net.exec_prefix(p["name"]), domain=False)
            mon = self.start("topic-monitor", "--name", "monitor", "--features", "--local-map",
                             "--estimates", "hybrid", "--ack", "--timeout-s", "600", "--summary",
                             summary, *dds("monitor"), domain=False,
                             prefix=net.exec_prefix("monitor"), name="monitor")
            if drop > 0:
                net.drop("source", drop)
            self.start_planned(source, "--expect", "monitor", dds=dds("source"),
                               prefix=net.exec_prefix("source"), domain=False)
            mon.wait(660)  # a run that does not finish in the monitor's 600 s is a figure too
            s = json.loads(summary.read_text())
        finally:
            os.environ.pop("RELOC_DDS_HEARTBEAT_MS", None)
            for p in self.processes:
                p.kill()
            self.processes.clear()
            net.destroy()
        return {"heartbeat_ms": heartbeat_ms, "drop": drop, "latency_us": s["latency_us"],
                "viewpoints": s["viewpoints_complete"], "elapsed_s": s["elapsed_s"],
                "complete": s["complete"]}


if __name__ == "__main__":
    why = netns.available()
    if why:
        sys.exit(f"bench-pipeline --net: {why}")
    result = unittest.TextTestRunner(verbosity=0).run(NetBench())
    sys.exit(0 if result.wasSuccessful() else 1)
