"""DDS Security (docs/security.md): a keystore made by scripts/make-keystore (a CA, an identity
per service, signed governance and permissions), every stage run with --dds-security.
- the whole secure pipeline gives the in-process estimates, viewpoint by viewpoint;
- an outsider cannot get in: a participant without a certificate, and one with a certificate
  from another CA, receive nothing of a secure run on the same domain while it goes on;
- a valid service publishing a topic its permissions do not grant is refused (the writer is not
  created: exit 1, the topic named);
- a permissions document re-signed by the wrong key is rejected at start with a clear message
  (exit 2)."""

import os
import shutil
import subprocess
import unittest
import unittest.mock

from harness import SOURCE_DIR, PipelineTestCase, read_viewpoints, restart_profile, skip_unless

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

    def outsider(self, name, *args):
        """A topic-monitor that listens to everything of the run for a while."""
        summary = self.tmp / f"{name}.json"
        return self.start("topic-monitor", "--name", name, "--features", "--local-map",
                          "--estimates", "hybrid", "--timeout-s", "12", "--summary", summary,
                          *args, name=name), summary

    def test_the_secure_pipeline_gives_the_in_process_estimates(self):
        # Over UDP only, as the restart tests: on the default profile (shared memory and UDP) a
        # secure run under a full suite's load stalled before its first viewpoint in about 1 of
        # 7 suites, one pair of stages never matched (a relocator's local_map reader and SEIF's
        # writer; once SEIF's inputs), as shared memory in Fast DDS 2.9 at times never matches a
        # restarted participant (docs/operations.md). Issue 22 tracks the cause.
        restart_profile(self)
        self.secure(self.make_keystore("keystore"))
        out = self.tmp / "secure"
        evaluator = self.start_pipeline("0.3", out, schemes=SCHEMES)
        self.assertEqual(evaluator.wait(180), 0, self.outputs())
        self.assert_same_estimates(read_viewpoints(out / "viewpoints.csv"),
                                   self.in_process_estimates("0.3", SCHEMES), SCHEMES)

    def test_no_outsider_gets_anything_of_a_secure_run(self):
        keystore = self.make_keystore("keystore")
        other = self.make_keystore("other-ca")
        # Outsiders first (no RELOC_DDS_SECURITY in their environment yet): no certificate, and
        # a certificate of another CA. They listen for 12 s while the secure run goes on.
        plain, plain_summary = self.outsider("plain")
        foreign, foreign_summary = self.outsider("foreign", "--dds-security", other,
                                                 "--dds-identity", "topic-monitor")
        self.secure(keystore)
        self.start_pipeline("0.3", self.tmp / "secure", schemes=SCHEMES)
        for p, summary in ((plain, plain_summary), (foreign, foreign_summary)):
            p.wait(30)
            s = self.read_json(summary)
            self.assertEqual(s["run_id"], 0, s)  # not even the run's description
            self.assertEqual(s["viewpoints_complete"], 0, s)
            self.assertEqual(s["returns"], 0, s)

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
