"""Helpers for the multi-process tests: start the project's executables on the test's own DDS
domain with the project's localhost profile, wait on conditions (a line of output, an exit) with
hard timeouts, and always stop what was started."""

import csv
import json
import os
import pathlib
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest
import unittest.mock

BIN_DIR = pathlib.Path(os.environ.get("RELOC_BIN_DIR", "../../build/bin")).resolve()
SOURCE_DIR = pathlib.Path(os.environ.get("RELOC_SOURCE_DIR", "../..")).resolve()
# MR.CLAM Dataset 6, where the dataset player finds it ($RELOC_DATA_DIR, else the shared data
# folder beside the project); the tests that read it are skipped when it is not there.
DATA_DIR = pathlib.Path(os.environ.get("RELOC_DATA_DIR", SOURCE_DIR.parent / "shared" / "data"))
MRCLAM_DATASET6 = DATA_DIR / "mrclam" / "MRCLAM_Dataset6"
DOMAIN = os.environ.get("RELOC_TEST_DOMAIN", "42")


SCHEMES = ("hybrid", "depth-first", "breadth-first")
# Tests that kill and restart a stage on loopback run over UDP only (the localhost-udp profile,
# now the default; given to every process by RELOC_DDS_PROFILE all the same, so that a test never
# depends on the default) and restart after the lease (3 s). With the shared-memory transport
# (Fast DDS 2.9, the localhost profile) a restarted participant was at times never matched again
# by some of the others (scripts/bench-restarts: 4 to 18 of 20 restarts in a row rejoined,
# against 20 of 20 over UDP; docs/operations.md).
RESTART_PROFILE = "localhost-udp"
RESTART_DELAY_S = 3.5


def restart_profile(testcase):
    """Gives every process the test starts the restart profile (see RESTART_PROFILE)."""
    patch = unittest.mock.patch.dict(os.environ, {"RELOC_DDS_PROFILE": RESTART_PROFILE})
    patch.start()
    testcase.addCleanup(patch.stop)
# Everything the relocators decide (timings excluded: they are measured, not computed).
ESTIMATE_COLUMNS = (
    "state", "valid", "x_m", "y_m", "theta_rad", "psi_x_m", "psi_y_m", "psi_theta_rad",
    "best_inliers", "best_scorings", "hypotheses", "features", "new_hypotheses", "pairs_scored",
    "group_sizes", "group_draws", "error_m", "true_x_m", "true_y_m")


def read_viewpoints(path, robot=None):
    """An evaluator's or reloc-eval's viewpoints.csv: {(scheme, seq): row} (reloc-eval's with
    --robots: `robot`'s rows)."""
    with open(path) as f:
        return {(r["scheme"], int(r["seq"])): r for r in csv.DictReader(f)
                if robot is None or int(r["robot"]) == robot}


class Process:
    """A child process whose stderr and stdout are collected line by line in the background."""

    def __init__(self, args, name, env=None):
        self.name = name
        self.lines = []
        self._cond = threading.Condition()
        # A process group of its own: a wrapper (`fastdds`, `ip netns exec`) and what it starts
        # are signalled and killed together.
        self.proc = subprocess.Popen(
            args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, bufsize=1,
            start_new_session=True, env=env)
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self):
        for line in self.proc.stdout:
            with self._cond:
                self.lines.append(line.rstrip("\n"))
                self._cond.notify_all()
        self.proc.stdout.close()
        with self._cond:
            self._cond.notify_all()

    def wait_for_line(self, needle, timeout_s):
        """Returns the first output line containing `needle`; fails after timeout_s."""
        deadline = time.monotonic() + timeout_s
        with self._cond:
            while True:
                for line in self.lines:
                    if needle in line:
                        return line
                remaining = deadline - time.monotonic()
                if remaining <= 0 or (self.proc.poll() is not None and not self._reader.is_alive()):
                    raise AssertionError(
                        f"{self.name}: no line containing {needle!r} within {timeout_s} s; "
                        f"output:\n" + self.output())
                self._cond.wait(min(remaining, 0.5))

    def wait(self, timeout_s):
        try:
            code = self.proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            self.kill()
            raise AssertionError(f"{self.name} did not exit within {timeout_s} s; output:\n"
                                 + self.output())
        self._reader.join(timeout=5)
        return code

    def signal(self, sig):
        if self.proc.poll() is None:
            self._signal_group(sig)

    def kill(self):
        self._signal_group(signal.SIGKILL)  # also children left by an exited wrapper
        if self.proc.poll() is None:
            self.proc.wait()

    def _signal_group(self, sig):
        try:
            os.killpg(self.proc.pid, sig)
        except ProcessLookupError:
            pass

    def output(self):
        with self._cond:
            return "\n".join(self.lines)


def skip_unless(why_not):
    """Skips a test class when `why_not` (a reason) is set, unless RELOC_TEST_NO_SKIP=1 (CI):
    then the class fails, so that a missing tool cannot pass for a green run."""
    def decorate(cls):
        if why_not is None:
            return cls
        if os.environ.get("RELOC_TEST_NO_SKIP") == "1":
            def fail(self):
                raise AssertionError(f"cannot run: {why_not} (RELOC_TEST_NO_SKIP=1)")
            cls.setUp = fail
            return cls
        return unittest.skip(why_not)(cls)
    return decorate


JS_DIR = SOURCE_DIR / "tests" / "js"


def js_missing():
    """Why the npm reference implementations (tests/js, installed by scripts/setup) cannot run,
    or None."""
    if not (JS_DIR / "node_modules" / "@mcap" / "core").is_dir():
        return f"{JS_DIR}/node_modules is not installed (scripts/setup installs it)"
    if subprocess.run(["node", "--version"], capture_output=True).returncode != 0:
        return "node is not installed"
    return None


def run_js(script, *args, timeout_s=120):
    """Runs tests/js/SCRIPT with node; returns (exit code, stdout, stderr)."""
    done = subprocess.run(["node", str(JS_DIR / script), *map(str, args)], capture_output=True,
                          text=True, timeout=timeout_s, cwd=JS_DIR)
    return done.returncode, done.stdout, done.stderr


class PipelineTestCase(unittest.TestCase):
    """Starts executables on this test's domain and kills any left running at the end."""

    def setUp(self):
        self.processes = []
        self.tmp = pathlib.Path(tempfile.mkdtemp(prefix="reloc-test-"))
        # Registered first, so run last (after tearDown and every other cleanup).
        self.addCleanup(self._remove_tmp_if_passed)

    def _remove_tmp_if_passed(self):
        """The test's folder (logs, plans, keystores with their CA keys) goes once the test has
        passed or was skipped; a failed test's stays for its logs (and RELOC_KEEP_TMP=1 keeps
        every one)."""
        result = getattr(getattr(self, "_outcome", None), "result", None)
        failed = result is None or any(t is self for t, _ in (*result.errors, *result.failures))
        if failed or os.environ.get("RELOC_KEEP_TMP"):
            print(f"{self.id()}: its files are in {self.tmp}", file=sys.stderr)
            return
        shutil.rmtree(self.tmp, ignore_errors=True)

    def tearDown(self):
        # SIGINT first: a participant that exits cleanly removes its shared-memory segments
        # (SIGKILL would leave them in /dev/shm); whatever still runs after 3 s is killed.
        for p in self.processes:
            p.signal(signal.SIGINT)
        deadline = time.monotonic() + 3.0
        for p in self.processes:
            try:
                p.proc.wait(timeout=max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                pass
            p.kill()

    def start(self, executable, *args, name=None, domain=True, prefix=()):
        """Starts a project executable (after `prefix`, e.g. `ip netns exec NS`)."""
        argv = [*map(str, prefix), str(BIN_DIR / executable), *map(str, args)]
        if domain:
            argv += ["--domain", DOMAIN]
        p = Process(argv, name or executable)
        self.processes.append(p)
        return p

    def start_command(self, argv, name, env=None):
        """Starts any command (not a project executable), stopped at the end like the others."""
        p = Process([*map(str, argv)], name, env)
        self.processes.append(p)
        return p

    def start_discovery_server(self, address, port=11811, prefix=()):
        """A discovery server (id 0) listening on address:port, once it is up: the executable
        behind `fastdds discovery` (fastdds-tools), without its Python wrapper, which does not
        pass a signal on: the server then dies by SIGKILL and leaves its shared-memory segments.
        Stop it with SIGINT (it cleans up; on SIGTERM it does not).

        The server's UDP transport is restricted to its own address (an XML profile, -x): the
        clients whitelist their interface, and a server on the same machine without a whitelist
        at times died on an assertion in Fast DDS 2.9's statistics code
        (OutputTrafficManager::set_statistics_message_data, `it != collection_.end()`: the soak's
        server, once in a full suite on 2026-12-21), eProsima/Fast-DDS#3285, whose workaround
        this is (fixed upstream after 2.9)."""
        profile = self.tmp / f"discovery-server-{address}-{port}.xml"
        profile.write_text(
            '<?xml version="1.0" encoding="UTF-8"?>\n'
            '<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>\n'
            '  <transport_descriptors><transport_descriptor>\n'
            '    <transport_id>server_udp</transport_id><type>UDPv4</type>\n'
            f'    <interfaceWhiteList><address>{address}</address></interfaceWhiteList>\n'
            '  </transport_descriptor></transport_descriptors>\n'
            '  <participant profile_name="discovery_server" is_default_profile="true"><rtps>\n'
            '    <prefix>44.53.00.5f.45.50.52.4f.53.49.4d.41</prefix>\n'
            '    <useBuiltinTransports>false</useBuiltinTransports>\n'
            '    <userTransports><transport_id>server_udp</transport_id></userTransports>\n'
            '    <builtin><discovery_config><discoveryProtocol>SERVER</discoveryProtocol>\n'
            '    </discovery_config><metatrafficUnicastLocatorList><locator><udpv4>\n'
            f'      <address>{address}</address><port>{port}</port>\n'
            '    </udpv4></locator></metatrafficUnicastLocatorList></builtin>\n'
            '  </rtps></participant>\n'
            '</profiles></dds>\n')
        server = self.start_command([*prefix, "fast-discovery-server", "-x", profile],
                                    "discovery-server")
        server.wait_for_line("Server is running", 20)
        return server

    def outputs(self, last_lines=40):
        """The last lines of every process started, for a failure message."""
        return "\n".join(f"--- {p.name}:\n" + "\n".join(p.output().splitlines()[-last_lines:])
                         for p in self.processes)

    def run_tool(self, executable, *args, timeout_s=60):
        """Runs to completion without DDS options; returns (exit code, combined output)."""
        done = subprocess.run([str(BIN_DIR / executable), *map(str, args)], capture_output=True,
                              text=True, timeout=timeout_s)
        return done.returncode, done.stdout + done.stderr

    def describe(self, *args):
        code, out = self.run_tool("sensor-simulator", "--describe", *args)
        self.assertEqual(code, 0, out)
        return json.loads(out)

    def plan(self, out, schemes=SCHEMES, scenario=None, settings=(), without=()):
        """The processes of the default pipeline (pipelines/default.textproto) as reloc-plan
        makes them, one relocator per scheme, the evaluator writing to `out`, the stages in
        `without` left out: a list of {name, stage, executable, args, lockstep_consumer} in start
        order."""
        args = ["--format", "json", "--out", out,
                "--instances", "ransac-relocator=" + ",".join(schemes)]
        for stage in without:
            args += ["--without", stage]
        if scenario:
            args += ["--scenario", scenario]
        for setting in settings:
            args += ["--set", setting]
        code, text = self.run_tool("reloc-plan", *args)
        self.assertEqual(code, 0, text)
        return json.loads(text)["process"]

    def start_planned(self, process, *extra, name=None, dds=(), prefix=(), domain=True):
        """Starts one process of a plan (with `extra` arguments after the plan's)."""
        return self.start(process["executable"], *process["args"], *extra, *dds,
                          name=name or process["name"], prefix=prefix, domain=domain)

    def start_pipeline(self, ratio, out, schemes=SCHEMES, dds=(), dds_per_stage=None,
                       prefixes=None, scenario=None, source_args=(), settings=()):
        """The whole pipeline in lockstep as pipelines/default.textproto describes it, one process
        per stage (the source decided by the scenario), the evaluator writing to `out`.
        `dds`: DDS options for every process, or `dds_per_stage[name]` per process;
        `prefixes[name]`: a command prefix per process (names: source, landmark-detector, seif,
        evaluator, and each scheme); `scenario`: a scenario file for every stage (default: the
        default scenario) at change ratio `ratio` and the `settings` (FIELD=VALUE);
        `source_args`: more for the source. Returns the evaluator."""
        prefixes = prefixes or {}
        dds_per_stage = dds_per_stage or {}
        extra = {"source": source_args, "evaluator": ("--timeout-s", "150")}
        started = {}
        for p in self.plan(out, schemes, scenario, [f"change.ratio={ratio}", *settings]):
            name = p["name"]
            started[name] = self.start_planned(p, *extra.get(name, ()),
                                               dds=dds_per_stage.get(name, dds),
                                               prefix=prefixes.get(name, ()))
        return started["evaluator"]

    def in_process_estimates(self, ratio, schemes=SCHEMES, scenario=None, settings=(),
                             robots=None):
        """reloc-eval's estimates of a scenario (default: the default one) at `ratio` with the
        `settings` (FIELD=VALUE): {(scheme, seq): row}; with `robots` (its --robots: "all"),
        every robot of the fleet, each run as it lives in the fleet: {robot: {(scheme, seq):
        row}}."""
        single = self.tmp / ("single-" + "-".join([ratio, *settings, robots or ""]))
        scenario_args = ("--scenario", scenario) if scenario else ()
        for setting in settings:
            scenario_args += ("--set", setting)
        if robots:
            scenario_args += ("--robots", robots)
        code, text = self.run_tool("reloc-eval", "--ratios", ratio, "--schemes", ",".join(schemes),
                                   "--jobs", "2" if robots else "1", "--viewpoints", "--out",
                                   single, *scenario_args, timeout_s=300)
        self.assertEqual(code, 0, text)
        if not robots:
            return read_viewpoints(single / "viewpoints.csv")
        with open(single / "viewpoints.csv") as f:
            ran = sorted({int(r["robot"]) for r in csv.DictReader(f)})
        return {robot: read_viewpoints(single / "viewpoints.csv", robot) for robot in ran}

    def assert_same_estimates(self, multi_rows, single_rows, schemes=SCHEMES, viewpoints=400):
        self.assertEqual(len(single_rows), viewpoints * len(schemes))
        self.assertEqual(sorted(multi_rows), sorted(single_rows))
        for key, expected in single_rows.items():
            for column in ESTIMATE_COLUMNS:
                self.assertEqual(multi_rows[key][column], expected[column], f"{key} {column}")

    @staticmethod
    def paper_text():
        return (SOURCE_DIR / "scenarios" / "paper.textproto").read_text()

    @staticmethod
    def read_json(path):
        with open(path) as f:
            return json.load(f)
