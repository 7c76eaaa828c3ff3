"""Restarts in a row (issue 22; scripts/bench-restarts): one stage of the default lockstep
pipeline SIGKILLed and started again `kills` times in one run, `delay_s` after each kill (within
the participant lease or after it), on a chosen DDS profile. A restart has rejoined when the run
moves on past the viewpoint it was killed at; the run must then complete with every viewpoint,
and for the stages whose restart leaves no trace (the source resumes its consumers' run, the
evaluator continues its record from its journal) the record must equal the in-process one.

Each kill waits for a viewpoint to be published, holds the evaluator (SIGSTOP) so that no
viewpoint is half published, kills, waits `delay_s`, restarts, and lets the evaluator go
(test_faults.py does the same once per stage)."""

import os
import re
import signal
import time
import unittest.mock

from harness import ESTIMATE_COLUMNS, read_viewpoints

RATIO = "0.3"
EXTRA = {"source": ("--resume", "--resume-wait-s", "2"),
         "evaluator": ("--timeout-s", "600", "--progress-every", "1")}
PROGRESS = re.compile(r"viewpoint (\d+)/400")
TRANSPARENT = ("source", "evaluator")  # restarts that leave the record as in-process


def run_stage(t, profile, stage, kills, delay_s, schemes=("hybrid",)):
    """One run on `profile` with `stage` restarted `kills` times; returns a report dict."""
    patch = unittest.mock.patch.dict(os.environ, {"RELOC_DDS_PROFILE": profile})
    patch.start()
    try:
        out = t.tmp / f"{profile}-{stage}"
        plan = {p["name"]: p for p in t.plan(out, schemes, settings=[f"change.ratio={RATIO}"])}
        procs = {name: t.start_planned(p, *EXTRA.get(name, ())) for name, p in plan.items()}
        evaluators = [procs["evaluator"]]

        def progress():
            seen = 0
            for e in evaluators:
                for line in e.lines[-50:]:
                    m = PROGRESS.search(line)
                    if m:
                        seen = max(seen, int(m.group(1)))
            return seen

        rejoined = 0
        failure = ""
        started = time.monotonic()
        for k in range(kills):
            seq = 20 + k * (340 // max(1, kills))
            # The evaluator's progress (every instance's: a restarted one continues the record).
            deadline = time.monotonic() + 60
            while progress() < seq and time.monotonic() < deadline:
                time.sleep(0.05)
            if progress() < seq:
                failure = (f"restart {k}: the run stopped at viewpoint {progress()} (the "
                           f"restarted {stage} did not rejoin)" if k else
                           f"the run never reached viewpoint {seq}")
                break
            if k > 0:
                rejoined += 1  # the run moved on past the previous kill
            evaluator = procs["evaluator"]
            if stage != "evaluator":
                evaluator.signal(signal.SIGSTOP)
                time.sleep(0.3)
            procs[stage].signal(signal.SIGKILL)
            procs[stage].wait(10)
            time.sleep(delay_s)
            procs[stage] = t.start_planned(plan[stage], *EXTRA.get(stage, ()),
                                           name=f"{stage}-{k + 2}")
            if stage == "evaluator":
                evaluators.append(procs[stage])
            if stage != "evaluator":
                evaluator.signal(signal.SIGCONT)
        code = procs["evaluator"].wait(300) if not failure else None
        if not failure and code == 0:
            rejoined += 1  # the last restart: the run completed after it
        elif not failure:
            failure = f"the evaluator exited {code}"
        elapsed = time.monotonic() - started
        report = {"profile": profile, "stage": stage, "kills": kills, "delay_s": delay_s,
                  "rejoined": rejoined, "elapsed_s": round(elapsed, 1), "failure": failure}
        if not failure:
            summary = t.read_json(out / "summary.json")
            report["missing"] = sum(s["missing"] for s in summary["schemes"].values())
            if stage in TRANSPARENT:
                multi = read_viewpoints(out / "viewpoints.csv")
                single = t.in_process_estimates(RATIO, schemes)
                report["equal_to_in_process"] = sorted(multi) == sorted(single) and all(
                    multi[key][c] == row[c] for key, row in single.items()
                    for c in ESTIMATE_COLUMNS)
        else:
            report["outputs"] = t.outputs(10)
        return report
    finally:
        for p in t.processes:
            if p.proc.poll() is None:
                p.signal(signal.SIGCONT)
                p.signal(signal.SIGINT)
        for p in t.processes:
            try:
                p.proc.wait(5)
            except Exception:
                p.kill()
        t.processes.clear()
        patch.stop()
