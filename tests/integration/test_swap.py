"""Swapping components (docs/swapping.md): a user-written relocator (examples/
plain-ransac-relocator) runs beside the project's hybrid and depth-first relocators on the same
topics, and the evaluator records every stream in full."""

import unittest

from harness import PipelineTestCase, read_viewpoints


class SwapTest(PipelineTestCase):

    def test_a_user_written_relocator_beside_two_schemes(self):
        names = ("hybrid", "depth-first", "plain-ransac")
        expect = ",".join(("landmark-detector", "seif", "evaluator", *names))
        self.start("sensor-simulator", "--expect", expect, "--change-ratio", "0.3")
        self.start("landmark-detector", "--exit-when-done")
        self.start("seif", "--exit-when-done")
        for scheme in names[:2]:
            self.start("ransac-relocator", "--scheme", scheme, "--exit-when-done", name=scheme)
        plain = self.start("plain-ransac-relocator", "--exit-when-done")
        out = self.tmp / "out"
        evaluator = self.start("evaluator", "--schemes", ",".join(names), "--out", out,
                               "--timeout-s", "150")
        self.assertEqual(evaluator.wait(180), 0, self.outputs())
        self.assertEqual(plain.wait(30), 0, plain.output())
        summary = self.read_json(out / "summary.json")
        rows = read_viewpoints(out / "viewpoints.csv")
        for name in names:
            s = summary["schemes"][name]
            self.assertEqual(s["viewpoints"], 400, name)
            self.assertEqual(s["missing"], 0, name)
            self.assertEqual(len([k for k in rows if k[0] == name]), 400, name)
        print({name: summary["schemes"][name]["goal_error_m"] for name in names})
        self.assertLess(summary["schemes"]["hybrid"]["goal_error_m"], 2.0)


if __name__ == "__main__":
    unittest.main()
