"""The foxglove-bridge (services/foxglove-bridge) with the protocol's reference client
(@foxglove/ws-protocol, tests/js/check_bridge.mjs):
- a client that subscribes to every channel the bridge advertises gets and decodes samples of
  each during a lockstep run: the pipeline's topics against their IDL schemas, the
  visualization channels against their protobuf descriptors, those compared field by field with
  Foxglove's own schemas;
- a second client that subscribes to everything and then stops reading changes neither the
  pipeline's completion nor its estimates (in-process equal): it loses messages instead;
- malformed and oversized client messages are answered with an error status and survived;
- the bridge listens on 127.0.0.1 unless told otherwise, and it is no lockstep consumer: the run
  is not held up by it (it joins the pipeline like any subscriber)."""

import base64
import json
import os
import re
import socket
import struct
import time
import unittest

from harness import (BIN_DIR, DOMAIN, JS_DIR, SOURCE_DIR, PipelineTestCase, js_missing,
                     read_viewpoints, skip_unless)

SCHEMES = ("hybrid",)


class StalledViewer:
    """A viewer that subscribes and then stops reading: a raw WebSocket client with a 4 KiB
    receive buffer (so the bridge's buffer for it fills at once, not the kernel's), which reads
    the advertisements for `read_s`, subscribes to every channel seen, and never reads again."""

    def __init__(self, port, read_s):
        # The receive buffer is set before connecting: the window the handshake advertises
        # follows it.
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
        self.sock.connect(("127.0.0.1", port))
        key = base64.b64encode(os.urandom(16)).decode()
        self.sock.sendall((f"GET / HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\n"
                           f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\n"
                           "Sec-WebSocket-Version: 13\r\n"
                           "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n").encode())
        data = b""
        deadline = time.monotonic() + read_s
        self.sock.settimeout(0.2)
        # Until the visualization channels of the run are advertised (or read_s is up).
        while time.monotonic() < deadline and b"/hybrid/local_map" not in data:
            try:
                data += self.sock.recv(65536)
            except socket.timeout:
                pass
        # The server's text frames are unmasked: the advertised channel ids are in their JSON.
        ids = sorted({int(m) for m in re.findall(rb'"id":(\d+)', data)})
        self.subscribed = len(ids)
        self.send_text(json.dumps({"op": "subscribe", "subscriptions": [
            {"id": i, "channelId": i} for i in ids]}))

    def send_text(self, text):
        payload = text.encode()
        mask = os.urandom(4)
        head = bytes([0x81])
        if len(payload) < 126:
            head += bytes([0x80 | len(payload)])
        else:
            head += bytes([0x80 | 126]) + struct.pack(">H", len(payload))
        self.sock.sendall(head + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(payload)))

    def close(self):
        self.sock.close()


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@skip_unless(js_missing())
class FoxgloveBridgeTest(PipelineTestCase):

    def start_bridge(self):
        self.port = free_port()
        bridge = self.start("foxglove-bridge", "--port", self.port, "--client-buffer-mib", "1")
        bridge.wait_for_line("serving the Foxglove WebSocket protocol", 20)
        return bridge

    def client(self, role, *args):
        return self.start_command(
            ["node", JS_DIR / "check_bridge.mjs", f"ws://127.0.0.1:{self.port}", role, *args],
            f"client-{role}")

    def test_clients_get_every_channel_and_a_stalled_one_does_not_hold_up_the_run(self):
        bridge = self.start_bridge()
        self.assertIn(f"ws://127.0.0.1:{self.port}", bridge.output())
        subscriber = self.client("subscribe", "150")
        time.sleep(1.0)  # subscribed before the run starts (at the advertisement)
        out = self.tmp / "run"
        evaluator = self.start_pipeline("0.3", out, SCHEMES)
        # The stalled viewer reads until the visualization channels are advertised, subscribes
        # to everything, and stops reading.
        stalled = StalledViewer(self.port, 5.0)
        self.addCleanup(stalled.close)
        self.assertGreater(stalled.subscribed, 8)
        self.assertEqual(evaluator.wait(180), 0, self.outputs())
        self.assertEqual(subscriber.wait(60), 0, subscriber.output())
        report = json.loads(subscriber.output()[subscriber.output().index("{"):])
        self.assertEqual(report["errors"], [])
        topics = report["topics"]
        for topic in ("run_info", "global_map", "odometry", "scan", "ground_truth", "features",
                      "local_map", "estimate"):
            with self.subTest(topic=topic):
                self.assertGreater(topics[topic]["decoded"], 0)
                self.assertEqual(topics[topic]["decoded"], topics[topic]["received"])
        for topic in ("/world/global_map", "/robot1/true/pose", "/robot1/true/path",
                      "/robot1/hybrid/pose", "/robot1/hybrid/path", "/robot1/hybrid/local_map",
                      "/robot1/hybrid/hypothesis"):
            with self.subTest(topic=topic):
                self.assertIn(topic, topics)
                self.assertGreater(topics[topic]["decoded"], 0)
                self.assertEqual(topics[topic]["decoded"], topics[topic]["received"])
        # A reading client gets most viewpoints (with the 1 MiB buffer this test sets so that the
        # stalled viewer's fills at once, a reader slowed by a loaded machine loses some too:
        # 352 of 400 estimates once under the full suite); the global map, sent once, arrives
        # at subscription (each channel's newest message) or live.
        for topic in ("odometry", "scan", "estimate"):
            self.assertGreater(topics[topic]["decoded"], 200, topic)
            self.assertLessEqual(topics[topic]["decoded"], 400, topic)
        self.assertEqual(topics["/world/global_map"]["decoded"], 1)
        self.assertGreater(topics["/robot1/hybrid/hypothesis"]["decoded"], 100)
        # The stalled client held up nothing: the run completed with the in-process estimates.
        self.assert_same_estimates(read_viewpoints(out / "viewpoints.csv"),
                                   self.in_process_estimates("0.3", SCHEMES), SCHEMES)
        bridge.signal(2)
        self.assertEqual(bridge.wait(30), 0, bridge.output())
        line = bridge.wait_for_line("done:", 1)
        self.assertRegex(line, r"[1-9]\d* dropped for clients whose buffer was full")

    def test_the_demo_with_foxglove_serves_its_run_live_and_afterwards(self):
        self.port = free_port()
        out = self.tmp / "demo"
        demo = self.start_command(
            [SOURCE_DIR / "scripts" / "demo", "--no-build", f"--foxglove={self.port}", "--out", out],
            "demo", env={**os.environ, "RELOC_DOMAIN": DOMAIN,
                         "RELOC_BUILD_DIR": str(BIN_DIR.parent)})
        line = demo.wait_for_line("demo: Foxglove: open", 60)
        self.assertIn(f"ws://127.0.0.1:{self.port}", line)
        subscriber = self.client("subscribe", "120")
        demo.wait_for_line("serves the run's last state", 120)
        self.assertEqual(subscriber.wait(60), 0, subscriber.output())
        report = json.loads(subscriber.output()[subscriber.output().index("{"):])
        self.assertEqual(report["errors"], [])
        for scheme in ("hybrid", "depth-first", "breadth-first"):
            self.assertGreater(report["topics"][f"/robot1/{scheme}/hypothesis"]["decoded"], 0)
        # After the run, a new viewer still gets the run's last state (each channel's newest).
        late = self.client("subscribe", "3")
        late.wait(30)
        topics = json.loads(late.output()[late.output().index("{"):])["topics"]
        self.assertEqual(topics["/world/global_map"]["decoded"], 1)
        self.assertEqual(topics["/robot1/hybrid/local_map"]["decoded"], 1)
        demo.signal(2)
        demo.wait(30)
        self.assertIn("done:", (out / "foxglove-bridge.log").read_text())

    def test_malformed_and_oversized_client_messages_are_answered_and_survived(self):
        bridge = self.start_bridge()
        # A pipeline to deliver something once the abuse is over.
        self.start("sensor-simulator", "--mode", "realtime", "--rate", "50")
        abuse = self.client("abuse")
        self.assertEqual(abuse.wait(90), 0, abuse.output())
        report = json.loads(abuse.output()[abuse.output().index("{"):])
        self.assertEqual(report["errors"], [])
        self.assertEqual(report["levels"], [2])
        self.assertIn(report["oversizedClose"], (1009, 1006))
        self.assertIsNone(bridge.proc.poll(), "the bridge should survive its clients")
        bridge.signal(2)
        self.assertEqual(bridge.wait(30), 0, bridge.output())
        self.assertRegex(bridge.wait_for_line("done:", 1), r"(1[3-9]|[2-9]\d) client requests refused")

    def test_a_bad_bind_address_is_a_clear_error(self):
        code, text = self.run_tool("foxglove-bridge", "--bind", "no.such.address", "--port", "0",
                                   "--domain", "0", "--timeout-s", "1")
        self.assertEqual(code, 1, text)
        self.assertIn("--bind no.such.address", text)


if __name__ == "__main__":
    unittest.main()
