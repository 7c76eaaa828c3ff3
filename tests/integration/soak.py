"""A soak run: a long multi-process pipeline, one network namespace per stage (the
discovery-server profile over UDP, tests/integration/netns.py), while a fault injector SIGKILLs
and restarts every stage (the evaluator too) at random moments, cuts one host's link for several seconds and drops a
share of packets at random (iptables statistic match). Measures what the checks need: the
evaluator's record, every stage's resident memory over the run, shared-memory segments.

Used by test_soak.py (CI's short run) and scripts/soak (the long run: `scripts/soak --long`)."""

import json
import os
import pathlib
import random
import re
import signal
import threading
import time

import netns
from harness import BIN_DIR, SOURCE_DIR

SCHEMES = ("hybrid", "depth-first")
STAGES = ("source", "landmark-detector", "seif", *SCHEMES, "evaluator")  # the plan's names
HOSTS = ("discovery", *STAGES)


def zigzag_scenario(legs):
    """The paper's scenario on a zig-zag path: `legs` crossings of the mapped area, 30 m apart
    (about 420 viewpoints a leg)."""
    text = (SOURCE_DIR / "scenarios" / "paper.textproto").read_text()
    points = []
    for i in range(legs):
        x = -150 + 30 * i
        ys = (-95, 95) if i % 2 == 0 else (95, -95)
        points += [(x, ys[0]), (x, ys[1])]
    start, *middle, goal = points
    path = "path {\n"
    path += f"  start {{ x_m: {start[0]} y_m: {start[1]} }}\n"
    path += f"  goal {{ x_m: {goal[0]} y_m: {goal[1]} }}\n"
    for x, y in middle:
        path += f"  waypoints {{ x_m: {x} y_m: {y} }}\n"
    path += "  step_m: 0.5\n  speed_mps: 1.0\n}\n"
    text = re.sub(r"path \{.*?\n\}\n", path, text, count=1, flags=re.S)
    return text.replace('name: "paper"', f'name: "soak-{legs}-legs"')


def mrclam_scenario(robot, duration_s=0):
    """A real robot as the source: scenarios/mrclam6-robot1.textproto with dataset.robot set,
    and dataset.duration_s when given (the dataset-player plays UTIAS MR.CLAM Dataset 6 from the
    shared data folder)."""
    text = (SOURCE_DIR / "scenarios" / "mrclam6-robot1.textproto").read_text()
    duration = f"\n  duration_s: {duration_s}" if duration_s else ""
    text = re.sub(r"(?m)^(\s*robot:) 1$", rf"\1 {robot}{duration}", text, count=1)
    return re.sub(r'(?m)^name: "mrclam6-robot1"', f'name: "mrclam6-robot{robot}"', text, count=1)


def rss_kb(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        return None
    return None


def shm_entries():
    return set(os.listdir("/dev/shm"))


class Soak:
    """One soak run inside `testcase` (a PipelineTestCase, for process bookkeeping)."""

    def __init__(self, testcase, tag, subnet, legs, drops, kills, cut_s, seed, scenario=None):
        """`scenario`: the scenario's text (default: the paper's on a zig-zag of `legs`)."""
        self.t = testcase
        self.legs = legs
        self.scenario = scenario
        self.drops = list(drops)  # packet-drop shares, one phase each
        self.kills = kills        # how many kill+restart rounds over every stage
        self.cut_s = cut_s
        self.rng = random.Random(seed)
        self.seed = seed
        self.net = netns.TestNetwork(tag, HOSTS, subnet)
        self.procs = {}
        self.instances = []       # (stage, Process, [(progress, rss_kb)])
        self.events = []          # (progress, description)
        self.progress = 0
        self.total = None
        self.stop = threading.Event()
        self.lock = threading.Lock()

    # --- processes -------------------------------------------------------------------------
    def dds(self, host):
        return ["--dds-profile", "discovery-server", "--dds-discovery-server",
                f"{self.net.address('discovery')}:11811", "--dds-interface",
                self.net.address(host)]

    # Beyond the plan: a source that resumes its consumers' run, an evaluator that waits long.
    EXTRA = {"source": ("--resume", "--resume-wait-s", "3"),
             "evaluator": ("--timeout-s", "1800", "--progress-every", "100")}

    def launch(self, stage):
        p = self.t.start_planned(self.plan[stage], *self.EXTRA.get(stage, ()), *self.dds(stage),
                                 domain=False, prefix=self.net.exec_prefix(stage))
        with self.lock:
            self.procs[stage] = p
            self.instances.append((stage, p, []))
        return p

    # --- the run ---------------------------------------------------------------------------
    def run(self, out):
        self.out = str(out)
        self.scenario_path = str(pathlib.Path(out).parent / "soak.textproto")
        pathlib.Path(self.scenario_path).write_text(self.scenario or zigzag_scenario(self.legs))
        self.plan = {p["name"]: p for p in self.t.plan(self.out, SCHEMES, self.scenario_path)}
        assert sorted(self.plan) == sorted(STAGES), sorted(self.plan)
        pathlib.Path(out).mkdir(parents=True, exist_ok=True)
        shm_before = shm_entries()
        self.net.create()
        server = self.t.start_discovery_server(self.net.address("discovery"),
                                               prefix=self.net.exec_prefix("discovery"))
        for stage in STAGES:
            self.launch(stage)
        watchers = [threading.Thread(target=self.watch_progress, daemon=True),
                    threading.Thread(target=self.sample_memory, daemon=True)]
        for w in watchers:
            w.start()
        started = time.monotonic()
        self.inject_faults()
        code = self.procs["evaluator"].wait(1800)
        self.stop.set()
        elapsed = time.monotonic() - started
        for stage in STAGES:
            if stage != "evaluator":
                self.procs[stage].wait(60)
        server.signal(signal.SIGINT)  # a clean exit removes its shared-memory segments
        try:
            server.wait(10)
        finally:
            server.kill()
        self.net.destroy()
        return self.report(code, elapsed, shm_entries() - shm_before)

    def watch_progress(self):
        """The run's progress: the latest viewpoint any simulator instance published."""
        pattern = re.compile(r"viewpoint (\d+)/(\d+) published")
        seen = {}
        last_change, last_progress = time.monotonic(), 0
        while not self.stop.is_set():
            if self.progress != last_progress:
                last_change, last_progress = time.monotonic(), self.progress
            elif time.monotonic() - last_change > 30:
                print(f"soak: no progress for 30 s at viewpoint {self.progress}; the stages say:\n"
                      + self.t.outputs(15), flush=True)
                last_change = time.monotonic()
            with self.lock:
                sims = [p for s, p, _ in self.instances if s == "source"]
            for p in sims:
                lines = p.lines
                for line in lines[seen.get(id(p), 0):]:
                    m = pattern.search(line)
                    if m:
                        self.progress = max(self.progress, int(m.group(1)))
                        self.total = int(m.group(2))
                        if self.progress % 250 == 0:
                            print(f"soak: viewpoint {self.progress}/{self.total}", flush=True)
                seen[id(p)] = len(lines)
            time.sleep(0.2)

    def sample_memory(self):
        while not self.stop.is_set():
            with self.lock:
                instances = list(self.instances)
            for _, p, samples in instances:
                if p.proc.poll() is None:
                    kb = rss_kb(p.proc.pid)
                    if kb is not None:
                        samples.append((self.progress, kb))
            time.sleep(0.5)

    def wait_progress(self, viewpoint):
        while self.progress < viewpoint and self.procs["evaluator"].proc.poll() is None:
            time.sleep(0.1)

    def event(self, text):
        self.events.append((self.progress, text))
        print(f"soak: viewpoint {self.progress}/{self.total}: {text}", flush=True)

    def inject_faults(self):
        """Kills every stage, the evaluator too (it continues its record from its journal),
        `kills` times at random moments, one link cut, then the drop phases; all between 10 %
        and 90 % of the run. The run's end is the last evaluator instance's exit."""
        while self.total is None and self.procs["evaluator"].proc.poll() is None:
            time.sleep(0.1)
        n = self.total
        plan = []
        for _ in range(self.kills):
            for stage in STAGES:
                plan.append((self.rng.uniform(0.1, 0.8) * n, "kill", stage))
        plan.append((self.rng.uniform(0.1, 0.8) * n, "cut", self.rng.choice(STAGES[1:5])))
        phase = 0.8 / max(1, len(self.drops))
        for i, share in enumerate(self.drops):
            host = self.rng.choice(STAGES[:5])
            plan.append((n * (0.1 + i * phase), "drop", (host, share)))
            plan.append((n * (0.1 + i * phase) + n * phase * 0.5, "undrop", host))
        for at, what, arg in sorted(plan, key=lambda e: e[0]):
            self.wait_progress(at)
            if self.procs["evaluator"].proc.poll() is not None:
                return
            if what == "kill":
                p = self.procs[arg]
                p.signal(signal.SIGKILL)
                p.wait(10)
                time.sleep(1.0)
                self.launch(arg)
                self.event(f"killed and restarted {arg}")
            elif what == "cut":
                self.net.cut(arg, True)
                self.event(f"cut {arg}'s link for {self.cut_s} s")
                time.sleep(self.cut_s)
                self.net.cut(arg, False)
                self.event(f"{arg}'s link back")
            elif what == "drop":
                host, share = arg
                self.net.drop(host, share)
                self.event(f"dropping {share:.0%} of {host}'s packets")
            elif what == "undrop":
                self.net.drop(arg, 0)
                self.event(f"{arg}: no more drops")

    # --- the figures -----------------------------------------------------------------------
    def report(self, code, elapsed, shm_left):
        summary = {}
        summary_path = pathlib.Path(self.out) / "summary.json"
        if summary_path.exists():
            summary = json.loads(summary_path.read_text())
        memory = {}
        for stage in STAGES:
            # The instance that ran to the end, from a quarter of its span on (start-up done).
            runs = [samples for s, p, samples in self.instances if s == stage and samples]
            if not runs:
                continue
            samples = runs[-1]
            first_vp, last_vp = samples[0][0], samples[-1][0]
            settle = first_vp + (last_vp - first_vp) // 4
            after = [kb for vp, kb in samples if vp >= settle] or [samples[-1][1]]
            memory[stage] = {"instances": len(runs), "from_viewpoint": settle,
                             "to_viewpoint": last_vp, "rss_start_mb": after[0] / 1024,
                             "rss_end_mb": after[-1] / 1024,
                             "rss_peak_mb": max(kb for _, kb in samples) / 1024,
                             "growth_mb": (after[-1] - after[0]) / 1024}
        return {"exit_code": code, "elapsed_s": elapsed, "seed": self.seed,
                "viewpoints": self.total, "events": self.events, "summary": summary,
                "memory": memory, "shm_left": sorted(shm_left)}


def format_report(r):
    lines = [f"soak: {r['viewpoints']} viewpoints in {r['elapsed_s']:.0f} s, seed {r['seed']}, "
             f"evaluator exit {r['exit_code']}"]
    for vp, text in r["events"]:
        lines.append(f"  at viewpoint {vp}: {text}")
    for scheme, s in r["summary"].get("schemes", {}).items():
        lines.append(f"  {scheme}: goal error {s['goal_error_m']:.3f} m, state {s['final_state']}, "
                     f"viewpoints {s['viewpoints']}, missing {s['missing']}")
    for stage, m in r["memory"].items():
        lines.append(f"  {stage}: RSS {m['rss_start_mb']:.1f} -> {m['rss_end_mb']:.1f} MB "
                     f"(viewpoints {m['from_viewpoint']}-{m['to_viewpoint']}, growth "
                     f"{m['growth_mb']:+.1f} MB, peak {m['rss_peak_mb']:.1f} MB, "
                     f"{m['instances']} instance(s))")
    lines.append(f"  shared-memory entries left: {len(r['shm_left'])} {r['shm_left'][:6]}")
    return "\n".join(lines)
