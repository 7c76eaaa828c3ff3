"""scripts/sweep: reloc-eval's tables, then the plotting script's figure on its folder (reloc-eval
itself runs no interpreter). Also: reloc-eval's exit codes (2 for bad input)."""

import subprocess
import unittest

from harness import BIN_DIR, SOURCE_DIR, PipelineTestCase

SWEEP = SOURCE_DIR / "scripts" / "sweep"


class SweepTest(PipelineTestCase):

    def test_the_sweep_writes_its_tables_and_the_figure(self):
        out = self.tmp / "sweep"
        env = {"RELOC_BUILD_DIR": str(BIN_DIR.parent), "PATH": "/usr/bin:/bin"}
        done = subprocess.run([str(SWEEP), "--ratios", "0.5", "--seeds", "1", "--schemes",
                               "hybrid", "--jobs", "1", "--out", str(out)],
                              capture_output=True, text=True, timeout=120, env=env)
        self.assertEqual(done.returncode, 0, done.stdout + done.stderr)
        for name in ("results.csv", "summary.md", "performance.png"):
            self.assertTrue((out / name).stat().st_size > 0, name)
        self.assertIn("the figure: tools/plots/plot_sweep.py", done.stderr)

    def test_bad_input_exits_2(self):
        code, text = self.run_tool("reloc-eval", "--ratios", "0.5", "--schemes", "nonesuch")
        self.assertEqual(code, 2, text)
        self.assertIn("unknown scheme 'nonesuch'", text)
        code, text = self.run_tool("reloc-eval", "--set", "relocator.nope=1")
        self.assertEqual(code, 2, text)


if __name__ == "__main__":
    unittest.main()
