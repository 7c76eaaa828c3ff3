"""Helpers for the multi-process tests: start the project's executables on the test's own DDS
domain with the project's localhost profile, wait on conditions (a line of output, an exit) with
hard timeouts, and always stop what was started."""

import json
import os
import pathlib
import signal
import subprocess
import tempfile
import threading
import time
import unittest

BIN_DIR = pathlib.Path(os.environ.get("RELOC_BIN_DIR", "../../build/bin")).resolve()
SOURCE_DIR = pathlib.Path(os.environ.get("RELOC_SOURCE_DIR", "../..")).resolve()
DOMAIN = os.environ.get("RELOC_TEST_DOMAIN", "42")


class Process:
    """A child process whose stderr and stdout are collected line by line in the background."""

    def __init__(self, args, name):
        self.name = name
        self.lines = []
        self._cond = threading.Condition()
        self.proc = subprocess.Popen(
            args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, bufsize=1)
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
            self.proc.send_signal(sig)

    def kill(self):
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()

    def output(self):
        with self._cond:
            return "\n".join(self.lines)


class PipelineTestCase(unittest.TestCase):
    """Starts executables on this test's domain and kills any left running at the end."""

    def setUp(self):
        self.processes = []
        self.tmp = pathlib.Path(tempfile.mkdtemp(prefix="reloc-test-"))

    def tearDown(self):
        for p in self.processes:
            p.kill()

    def start(self, executable, *args, name=None, domain=True):
        argv = [str(BIN_DIR / executable), *map(str, args)]
        if domain:
            argv += ["--domain", DOMAIN]
        p = Process(argv, name or executable)
        self.processes.append(p)
        return p

    def run_tool(self, executable, *args, timeout_s=60):
        """Runs to completion without DDS options; returns (exit code, combined output)."""
        done = subprocess.run([str(BIN_DIR / executable), *map(str, args)], capture_output=True,
                              text=True, timeout=timeout_s)
        return done.returncode, done.stdout + done.stderr

    def describe(self, *args):
        code, out = self.run_tool("sensor-simulator", "--describe", *args)
        self.assertEqual(code, 0, out)
        return json.loads(out)

    @staticmethod
    def paper_text():
        return (SOURCE_DIR / "scenarios" / "paper.textproto").read_text()

    @staticmethod
    def read_json(path):
        with open(path) as f:
            return json.load(f)
