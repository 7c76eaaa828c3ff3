"""DDS Security (docs/security.md): a keystore made by scripts/make-keystore (a CA, an identity
per service, signed governance and permissions), every stage run with --dds-security.
- the whole secure pipeline gives the in-process estimates, viewpoint by viewpoint, while
  outsiders keep trying to join it throughout (bench_hostile.py: no certificate, another CA,
  permissions signed by another CA, permissions that grant nothing, a valid peer that joins and
  is killed again and again), and none of them receives anything of it (scripts/bench-hostile
  repeats this run 20 times);
- a valid service publishing a topic its permissions do not grant is refused (the writer is not
  created: exit 1, the topic named);
- a permissions document re-signed by the wrong key is rejected at start with a clear message
  (exit 2)."""

import os
import shutil
import subprocess
import unittest
import unittest.mock

import bench_hostile
from harness import SOURCE_DIR, PipelineTestCase, skip_unless

MAKE_KEYSTORE = SOURCE_DIR / "scripts" / "make-keystore"
WHY_NOT = "openssl is not installed (scripts/setup installs it)" if shutil.which("openssl") is None \
    else None
SCHEMES = ("hybrid",)  # one relocator: fewer secure handshakes, the same check


@skip_unless(WHY_NOT)
class SecurityTest(PipelineTestCase):

    def make_keystore(self, name):
        path = self.tmp / name
        done = subprocess.run([str(MAKE_KEYSTORE), str(path)], capture_output=True, text=True,
                              timeout=120)
        self.assertEqual(done.returncode, 0, done.stdout + done.stderr)
        return path

    def secure(self, keystore):
        patch = unittest.mock.patch.dict(os.environ, {"RELOC_DDS_SECURITY": str(keystore)})
        patch.start()
        self.addCleanup(patch.stop)

    def test_the_secure_pipeline_completes_with_hostile_peers_trying_throughout(self):
        # Every kind of outsider but churn: with peers killed (leases expiring) among peers that
        # leave cleanly, Fast DDS 2.9.1 can deadlock a stage's participant (eProsima/Fast-DDS#6502),
        # which the stage's watchdog turns into exit 75 and a restart (scripts/bench-hostile runs
        # all five kinds, 20 runs). Without churn no lease expires: the run must complete with
        # nothing restarted and the in-process estimates.
        keystores = bench_hostile.make_keystores(self.tmp)
        self.secure(keystores["run"])
        kinds = tuple(k for k in bench_hostile.OUTSIDERS if k != "churn")
        report = bench_hostile.run_once(self, keystores, 1, SCHEMES, kinds)
        self.assertEqual(report["exit"], 0, report["outputs"])
        self.assertEqual(report["restarts"], {}, report["outputs"])
        self.assertEqual(sorted(report["tries"]), sorted(kinds))
        self.assertTrue(all(n >= 1 for n in report["tries"].values()), report["tries"])
        self.assertEqual(report["leaks"], 0, report)
        self.assert_same_estimates(report["rows"], self.in_process_estimates("0.3", SCHEMES),
                                   SCHEMES)

    def test_a_topic_its_permissions_do_not_grant_is_refused(self):
        self.secure(self.make_keystore("keystore"))
        # The detector's code under the topic-monitor's identity, which may read everything the
        # detector reads but publish only acknowledgements: the features writer is refused.
        code, text = self.run_tool("landmark-detector", "--dds-identity", "topic-monitor",
                                   "--domain", "99")
        self.assertEqual(code, 1, text)
        self.assertIn("cannot create a writer on topic features", text)

    def test_permissions_signed_by_the_wrong_key_are_rejected_at_start(self):
        keystore = self.make_keystore("keystore")
        other = self.make_keystore("other-ca")
        seif = keystore / "seif"
        subprocess.run(["openssl", "smime", "-sign", "-text", "-in", str(seif / "permissions.xml"),
                        "-out", str(seif / "permissions.p7s"), "-signer",
                        str(other / "ca" / "permissions_ca.pem"), "-inkey",
                        str(other / "ca" / "permissions_ca.key")], check=True,
                       capture_output=True)
        self.secure(keystore)
        code, text = self.run_tool("seif", "--domain", "99")
        self.assertEqual(code, 2, text)
        self.assertIn("DDS Security refused to start participant 'seif' as identity 'seif'", text)


if __name__ == "__main__":
    unittest.main()
