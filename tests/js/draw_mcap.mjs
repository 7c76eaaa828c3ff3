// Draws what Foxglove's 3D panel shows of a recording's visualization channels at the end of
// the run, seen from above, as an SVG (the README's picture; no Foxglove needed): the global map
// around the path, the true path, each scheme's estimated path, the local map placed by each
// scheme's psi, and each scheme's best hypothesis (arrow and label). Reads the file with
// @mcap/core and decodes the channels as check_mcap.mjs does.
//   node tests/js/draw_mcap.mjs RECORDING.mcap OUT.svg [ROBOT]
import { McapIndexedReader } from "@mcap/core";
import { decompress } from "fzstd";
import { open, writeFile } from "node:fs/promises";

import { makeDecoder } from "./schemas.mjs";

const [path, out, robot = "1"] = process.argv.slice(2);
const file = await open(path);
const reader = await McapIndexedReader.Initialize({
  readable: {
    size: async () => BigInt((await file.stat()).size),
    read: async (offset, size) => {
      const b = Buffer.alloc(Number(size));
      await file.read(b, 0, Number(size), Number(offset));
      return b;
    },
  },
  decompressHandlers: { zstd: (data, size) => decompress(data, new Uint8Array(Number(size))) },
});
const errors = [];
const decoders = new Map();
for (const [id, channel] of reader.channelsById) {
  const schema = reader.schemasById.get(channel.schemaId);
  if (channel.messageEncoding !== "protobuf") continue;
  decoders.set(id, makeDecoder({ topic: channel.topic, schemaName: schema.name,
    schemaEncoding: schema.encoding, schemaData: schema.data,
    messageEncoding: channel.messageEncoding }, errors));
}
const last = {}; // topic -> the last decoded message
for await (const m of reader.readMessages()) {
  const d = decoders.get(m.channelId);
  if (d) last[reader.channelsById.get(m.channelId).topic] = d.decode(m.data);
}
await file.close();

function points(cloud) {
  const data = Buffer.from(cloud.data, "base64");
  const view = new DataView(data.buffer, data.byteOffset, data.byteLength);
  const out = [];
  for (let i = 0; i + 12 <= data.length; i += cloud.point_stride) {
    out.push([view.getFloat32(i, true), view.getFloat32(i + 4, true)]);
  }
  return out;
}
const poses = (m) => (m?.poses ?? []).map((p) => [p.position?.x ?? 0, p.position?.y ?? 0]);
const prefix = `/robot${robot}/`;
const schemes = [...new Set(Object.keys(last).filter((t) => t.startsWith(prefix) &&
  !t.startsWith(prefix + "true/")).map((t) => t.split("/")[2]))].sort();
const truePath = poses(last[prefix + "true/path"]);
if (!truePath.length) throw new Error(`no true path of robot ${robot} in ${path}`);
// Around the true path: an estimated path's early stretches (before relocation, the best
// hypothesis anywhere in the world) are cut at the frame.
const margin = 40;
const xs = truePath.map((p) => p[0]), ys = truePath.map((p) => p[1]);
const box = { x0: Math.min(...xs) - margin, x1: Math.max(...xs) + margin,
  y0: Math.min(...ys) - margin, y1: Math.max(...ys) + margin };
// Landscape: the world's y runs left to right.
const scale = 1100 / (box.y1 - box.y0);
const legend = 30 + 18 * schemes.length;
const W = 1100, H = Math.round((box.x1 - box.x0) * scale) + legend;
const X = ([x, y]) => ((y - box.y0) * scale).toFixed(1);
const Y = ([x, y]) => (H - legend - (x - box.x0) * scale).toFixed(1);
const inBox = ([x, y]) => x >= box.x0 && x <= box.x1 && y >= box.y0 && y <= box.y1;
const colors = ["#1f9e4a", "#d9730d", "#3b6fd4", "#a23bd4"];
const svg = [`<svg xmlns="http://www.w3.org/2000/svg" width="${W}" height="${H}" ` +
  `font-family="sans-serif" font-size="13"><rect width="100%" height="100%" fill="#15171c"/>`,
  `<clipPath id="frame"><rect width="${W}" height="${H - legend}"/></clipPath><g clip-path="url(#frame)">`];
for (const p of points(last["/world/global_map"] ?? { data: "", point_stride: 12 }).filter(inBox)) {
  svg.push(`<circle cx="${X(p)}" cy="${Y(p)}" r="1.6" fill="#8a8f99"/>`);
}
const line = (ps, color, width, dash = "") => svg.push(`<polyline fill="none" stroke="${color}" ` +
  `stroke-width="${width}"${dash ? ` stroke-dasharray="${dash}"` : ""} points="` +
  ps.map((p) => `${X(p)},${Y(p)}`).join(" ") + `"/>`);
line(truePath, "#f2f2f2", 2.5);
schemes.forEach((s, i) => {
  const c = colors[i % colors.length];
  line(poses(last[`${prefix}${s}/path`]), c, 1.2, "5 3");
  const local = last[`${prefix}${s}/local_map`];
  if (local) for (const p of points(local).filter(inBox)) {
    svg.push(`<circle cx="${X(p)}" cy="${Y(p)}" r="3" fill="none" stroke="${c}" stroke-width="1.2"/>`);
  }
});
svg.push("</g>");
// Labels: each scheme's hypothesis text, as the SceneUpdate carries it.
schemes.forEach((s, i) => {
  const text = last[`${prefix}${s}/hypothesis`]?.entities?.[0]?.texts?.[0]?.text ?? s;
  svg.push(`<text x="12" y="${H - legend + 20 + 18 * i}" fill="${colors[i % colors.length]}">` +
    `${text.replace(/&/g, "&amp;").replace(/</g, "&lt;")}</text>`);
});
svg.push(`<text x="12" y="${H - 8}" fill="#f2f2f2">robot ${robot}. white: true path; dashed: ` +
  `estimated paths; grey: global map; rings: the last local map placed by each psi</text></svg>`);
await writeFile(out, svg.join("\n"));
console.log(JSON.stringify({ out, schemes, errors }));
