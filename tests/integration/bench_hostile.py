"""Hostile peers against a secure run (issue 22; scripts/bench-hostile and test_security.py):
the secure lockstep pipeline (a keystore made by scripts/make-keystore, every stage with
--dds-security) runs while outsiders keep trying to join it, each in a loop of its own from
before the run starts until it ends:
- plain: a topic-monitor without DDS Security;
- foreign-ca: one with a keystore of another CA (its own governance and permissions);
- foreign-permissions: the run's identity CA and a valid certificate of it (the topic-monitor's),
  but permissions and governance signed by another permissions CA;
- nobody: the run's CAs and a valid certificate whose permissions grant no topic (it joins the
  domain, then cannot create a reader and exits);
- churn: a valid topic-monitor that joins and is SIGKILLed within a second or two, again and
  again (its participant never says goodbye: the others wait out its lease).
The run must complete with every viewpoint and the estimates of the in-process pipeline, and no
outsider may read anything of it (plain, foreign-ca, foreign-permissions: run_id 0 in their
summaries).

A peer leaving while another's lease expires can deadlock a secure participant's event thread
in Fast DDS 2.9.1 (eProsima/Fast-DDS#6502; churn against the others, which leave cleanly, does
it): the stage's watchdog (common/node event_watchdog.h) then exits with 75 and the run here
restarts it as compose's restart policy would, so the run completes; its record is then not the
in-process one. The CI test (test_security.py) runs the kinds that cannot cause it."""

import json
import os
import random
import subprocess
import threading
import time

from harness import BIN_DIR, DOMAIN, ESTIMATE_COLUMNS, SOURCE_DIR, read_viewpoints

MAKE_KEYSTORE = SOURCE_DIR / "scripts" / "make-keystore"
EXIT_DDS_STALLED = 75  # event_watchdog.h kExitDdsStalled
OUTSIDERS = ("plain", "foreign-ca", "foreign-permissions", "nobody", "churn")
LISTEN = ("--features", "--local-map", "--estimates", "hybrid")


def make_keystores(tmp):
    """The run's keystore (with the identity `nobody`, granted nothing), another CA's, and the
    mixed one of foreign-permissions; returns {name: path}."""
    def make(path, *args):
        done = subprocess.run([str(MAKE_KEYSTORE), str(path), *args], capture_output=True,
                              text=True, timeout=120)
        if done.returncode != 0:
            raise AssertionError(done.stdout + done.stderr)
    run, other = tmp / "keystore", tmp / "other-ca"
    make(run)
    nobody = tmp / "nobody.txt"
    nobody.write_text("nobody - -\n")
    make(run, "--identities", nobody)
    make(other)
    # The run's identity CA and topic-monitor certificate; the other CA's permissions CA,
    # governance and (re-made for the run's identity) permissions.
    mixed = tmp / "foreign-permissions"
    (mixed / "ca").mkdir(parents=True)
    (mixed / "topic-monitor").mkdir()
    for src, dst in ((run / "ca" / "identity_ca.pem", mixed / "ca" / "identity_ca.pem"),
                     (other / "ca" / "permissions_ca.pem", mixed / "ca" / "permissions_ca.pem"),
                     (other / "governance.p7s", mixed / "governance.p7s"),
                     (run / "topic-monitor" / "cert.pem", mixed / "topic-monitor" / "cert.pem"),
                     (run / "topic-monitor" / "key.pem", mixed / "topic-monitor" / "key.pem"),
                     (other / "topic-monitor" / "permissions.p7s",
                      mixed / "topic-monitor" / "permissions.p7s")):
        dst.write_bytes(src.read_bytes())
    return {"run": run, "other": other, "mixed": mixed}


class Outsider(threading.Thread):
    """One outsider kind, started again and again until stop() (each try a topic-monitor on the
    run's domain that listens for a few seconds, or is killed early: churn)."""

    def __init__(self, kind, keystores, tmp, seed):
        super().__init__(daemon=True)
        self.kind, self.tmp = kind, tmp
        self.random = random.Random(seed)
        security = {"plain": (),
                    "foreign-ca": ("--dds-security", keystores["other"]),
                    "foreign-permissions": ("--dds-security", keystores["mixed"]),
                    "nobody": ("--dds-security", keystores["run"], "--dds-identity", "nobody"),
                    "churn": ("--dds-security", keystores["run"])}[kind]
        self.args = [str(a) for a in security]
        self.tries = 0
        self.leaks = []  # summaries of tries that read something of the run
        self._halt = threading.Event()

    def stop(self):
        self._halt.set()

    def run(self):
        while not self._halt.is_set():
            self.tries += 1
            summary = self.tmp / f"{self.kind}-{self.tries}.json"
            argv = [str(BIN_DIR / "topic-monitor"), "--name", f"{self.kind}-{self.tries}",
                    *LISTEN, "--timeout-s", "4", "--summary", str(summary), "--log-level",
                    "error", "--domain", DOMAIN, *self.args]
            # Not RELOC_DDS_SECURITY from the environment: an outsider's security is its own;
            # its DDS profile is the run's.
            env = {k: v for k, v in os.environ.items() if not k.startswith("RELOC_DDS_SECURITY")}
            p = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                 env=env)
            try:
                if self.kind == "churn":
                    self._halt.wait(self.random.uniform(0.3, 2.0))
                    p.kill()
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
            if self.kind in ("plain", "foreign-ca", "foreign-permissions") and summary.exists():
                s = json.loads(summary.read_text())
                if s["run_id"] != 0 or s["viewpoints_complete"] != 0 or s["returns"] != 0:
                    self.leaks.append(s)
            self._halt.wait(0.1)


def same_estimates(multi_rows, single_rows):
    """Whether a run's estimates are the in-process ones (every viewpoint, every estimate
    column: what assert_same_estimates checks)."""
    return sorted(multi_rows) == sorted(single_rows) and all(
        multi_rows[k][c] == row[c] for k, row in single_rows.items() for c in ESTIMATE_COLUMNS)


def run_once(t, keystores, index, schemes=("hybrid",), kinds=OUTSIDERS, timeout_s=150):
    """One secure run with the outsiders of `kinds` trying throughout; returns a report dict.
    A stage that exits with kExitDdsStalled (75: its participant deadlocked in Fast DDS 2.9,
    event_watchdog.h) is started again, as compose's restart policy does (the source with
    --resume); its restarts are counted, and such a run's record is not the in-process one."""
    outsiders = [Outsider(k, keystores, t.tmp, seed=index * 10 + i)
                 for i, k in enumerate(kinds)]
    for o in outsiders:
        o.start()
    time.sleep(2.0)  # they are there before the run starts
    out = t.tmp / f"secure-{index}"
    started = time.monotonic()
    extra = {"source": ("--resume", "--resume-wait-s", "2"), "evaluator": ("--timeout-s", "150")}
    plan = {p["name"]: p for p in t.plan(out, schemes, settings=["change.ratio=0.3"])}
    procs = {name: t.start_planned(p, *extra.get(name, ())) for name, p in plan.items()}
    restarts = {}
    code = None
    while time.monotonic() - started < timeout_s:
        for name, p in procs.items():
            if p.proc.poll() == EXIT_DDS_STALLED:  # the evaluator too: it replays its journal
                restarts[name] = restarts.get(name, 0) + 1
                procs[name] = t.start_planned(plan[name], *extra.get(name, ()),
                                              name=f"{name}-{restarts[name] + 1}")
        code = procs["evaluator"].proc.poll()
        if code is not None:
            break
        time.sleep(0.2)
    elapsed = time.monotonic() - started
    for o in outsiders:
        o.stop()
    for o in outsiders:
        o.join(40)
    report = {"run": index, "exit": code, "elapsed_s": round(elapsed, 1),
              "tries": {o.kind: o.tries for o in outsiders}, "restarts": restarts,
              "leaks": sum(len(o.leaks) for o in outsiders), "outputs": ""}
    if code == 0:
        report["rows"] = read_viewpoints(out / "viewpoints.csv")
    if code != 0 or restarts:
        # Every process's whole log, for the post-mortem; the last lines of each in the report.
        logs = t.tmp / f"logs-{index}"
        logs.mkdir(exist_ok=True)
        for p in t.processes:
            (logs / f"{p.name}.log").write_text(p.output())
        report["logs"] = str(logs)
        report["outputs"] = t.outputs(12)
    return report
