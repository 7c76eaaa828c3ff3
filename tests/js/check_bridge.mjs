// A client of the foxglove-bridge with the protocol's reference implementation
// (@foxglove/ws-protocol's FoxgloveClient over `ws`), in one of two roles (the stalled viewer of
// tests/integration/test_foxglove_bridge.py is a raw socket there, with a small receive buffer):
//   node check_bridge.mjs URL subscribe [SECONDS]  subscribes to every channel advertised (also
//       those advertised later) and decodes every message against its channel's schema
//       (schemas.mjs); stops once a finished run_info arrived and two quiet seconds passed, or
//       after SECONDS (default 120). Prints JSON: per topic the messages received and decoded,
//       and `errors` (empty for a good server). Exit status 1 when there are errors.
//   node check_bridge.mjs URL abuse                sends malformed and oversized messages, expects
//       an error status for each and the connection to stay open (then a subscription still
//       delivers), and a message over the server's limit to close only that connection.
//       Prints JSON; exit status 1 when the server did otherwise.
import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;

import { makeDecoder } from "./schemas.mjs";

const [url, role = "subscribe", secondsArg] = process.argv.slice(2);
const seconds = Number(secondsArg ?? 120);
const protocol = FoxgloveClient.SUPPORTED_SUBPROTOCOL;
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

function schemaData(channel) {
  return channel.schemaEncoding === "protobuf"
    ? Buffer.from(channel.schema, "base64")
    : channel.schema;
}

async function subscribe() {
  const errors = [];
  const topics = {};
  const decoders = new Map(); // subscription id -> { topic, decoder }
  const client = new FoxgloveClient({ ws: new WebSocket(url, [protocol]) });
  let finishedAt = null;
  let lastMessage = Date.now();
  let serverInfo = null;
  client.on("serverInfo", (info) => (serverInfo = info));
  client.on("error", (e) => errors.push(`socket: ${e.message ?? e}`));
  client.on("status", (s) => errors.push(`status from the server: ${s.message}`));
  client.on("advertise", (channels) => {
    for (const channel of channels) {
      topics[channel.topic] ??= { received: 0, decoded: 0, encoding: channel.encoding };
      let decoder = null;
      try {
        decoder = makeDecoder({
          topic: channel.topic,
          schemaName: channel.schemaName,
          schemaEncoding: channel.schemaEncoding,
          schemaData: schemaData(channel),
          messageEncoding: channel.encoding,
        }, errors);
      } catch (e) {
        errors.push(`${channel.topic}: ${e.message}`);
      }
      decoders.set(client.subscribe(channel.id), { topic: channel.topic, decoder });
    }
  });
  client.on("message", ({ subscriptionId, data }) => {
    lastMessage = Date.now();
    const s = decoders.get(subscriptionId);
    if (!s) return errors.push(`a message on unknown subscription ${subscriptionId}`);
    const t = topics[s.topic];
    t.received += 1;
    if (!s.decoder) return;
    try {
      const sample = s.decoder.decode(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
      t.decoded += 1;
      if (s.topic === "run_info" && sample.finished) finishedAt ??= Date.now();
    } catch (e) {
      if (errors.length < 20) errors.push(`${s.topic}: ${e.message}`);
    }
  });
  const deadline = Date.now() + seconds * 1000;
  while (Date.now() < deadline) {
    await sleep(100);
    if (finishedAt && Date.now() - Math.max(finishedAt, lastMessage) > 2000) break;
  }
  if (!serverInfo) errors.push("no serverInfo");
  if (!finishedAt) errors.push(`no finished run_info within ${seconds} s`);
  client.close();
  return { serverInfo: serverInfo && serverInfo.name, topics, errors };
}

// Opens a connection and collects what the server sends it.
function connect() {
  const ws = new WebSocket(url, [protocol]);
  const got = { statuses: [], channels: [], binary: 0, closed: null };
  ws.on("message", (data, binary) => {
    if (binary) return (got.binary += 1);
    const m = JSON.parse(data.toString());
    if (m.op === "status") got.statuses.push(m);
    if (m.op === "advertise") got.channels.push(...m.channels);
  });
  ws.on("close", (code) => (got.closed = code));
  ws.on("error", () => {});
  return new Promise((resolve) => ws.on("open", () => resolve({ ws, got })));
}

async function abuse() {
  const errors = [];
  const { ws, got } = await connect();
  await sleep(300);
  const bad = [
    "not json at all",
    JSON.stringify([1, 2, 3]),
    JSON.stringify({ no: "op" }),
    JSON.stringify({ op: "bogus" }),
    JSON.stringify({ op: "subscribe" }),
    JSON.stringify({ op: "subscribe", subscriptions: "x" }),
    JSON.stringify({ op: "subscribe", subscriptions: [{ id: "one", channelId: 1 }] }),
    JSON.stringify({ op: "subscribe", subscriptions: [{ id: 900, channelId: 99999 }] }),
    JSON.stringify({ op: "unsubscribe", subscriptionIds: 5 }),
    JSON.stringify({ op: "advertise", channels: [] }),
    "x".repeat(200 * 1024), // over the server's 64 KiB for a client message
    "z".repeat(4 * 1024 * 1024), // and more: still read, refused
    Buffer.from([1, 0, 0, 0, 0, 1, 2, 3]), // binary: client publishing, not offered
  ];
  for (const m of bad) ws.send(m);
  await sleep(1000);
  if (got.statuses.length !== bad.length) {
    errors.push(`${got.statuses.length} status messages for ${bad.length} bad requests`);
  }
  if (got.closed !== null) errors.push(`closed (${got.closed}) after bad requests`);
  // Still served: a good subscription delivers.
  const odometry = got.channels.find((c) => c.topic === "odometry");
  if (!odometry) errors.push("no odometry channel advertised");
  else ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1, channelId: odometry.id }] }));
  const deadline = Date.now() + 30000;
  while (got.binary === 0 && Date.now() < deadline) await sleep(100);
  if (got.binary === 0) errors.push("no message after the bad requests");
  ws.close();
  // A message over the server's frame limit (16 MiB) closes that connection (1009 sent; the
  // client, still sending, may see the connection reset: 1006), and only it.
  const big = await connect();
  big.ws.send("y".repeat(20 * 1024 * 1024));
  const until = Date.now() + 10000;
  while (big.got.closed === null && Date.now() < until) await sleep(100);
  if (big.got.closed !== 1009 && big.got.closed !== 1006) {
    errors.push(`an oversized frame: close code ${big.got.closed}`);
  }
  const after = await connect();
  await sleep(300);
  if (after.got.channels.length === 0) errors.push("no advertise to a client after the oversized one");
  after.ws.close();
  return {
    statuses: got.statuses.length,
    levels: [...new Set(got.statuses.map((s) => s.level))],
    messagesAfter: got.binary,
    oversizedClose: big.got.closed,
    errors,
  };
}

const roles = { subscribe, abuse };
if (!roles[role]) {
  console.error(`unknown role ${role}`);
  process.exit(2);
}
const result = await roles[role]();
console.log(JSON.stringify(result, null, 1));
process.exit(result.errors && result.errors.length ? 1 : 0);
