// Reads an MCAP file with the reference implementation (@mcap/core's indexed reader: footer,
// summary, chunk indexes, CRCs) and decodes every message against its channel's schema
// (omgidl schemas with @foxglove/omgidl-parser, CDR with @foxglove/omgidl-serialization;
// protobuf schemas, the visualization channels, with protobufjs from their FileDescriptorSet,
// as Foxglove decodes them). A foxglove.* protobuf schema is also compared, field by field
// (name, number, type, repeated), with Foxglove's own definition (@foxglove/schemas), so that
// Foxglove's panels find what they draw. Prints one JSON object: the summary's statistics, per
// topic the messages read and decoded, the distinct (robot, seq) headers, the attachments and
// metadata; and `errors`, every disagreement found (empty for a good file). Exit status 1 when
// there are errors.
//   node tests/js/check_mcap.mjs FILE
import { McapIndexedReader } from "@mcap/core";
import { decompress } from "fzstd";
import { open } from "node:fs/promises";

import { makeDecoder } from "./schemas.mjs";

const path = process.argv[2];
const file = await open(path);
const readable = {
  size: async () => BigInt((await file.stat()).size),
  read: async (offset, size) => {
    const buffer = Buffer.alloc(Number(size));
    await file.read(buffer, 0, Number(size), Number(offset));
    return buffer;
  },
};
const reader = await McapIndexedReader.Initialize({
  readable,
  decompressHandlers: { zstd: (data, size) => decompress(data, new Uint8Array(Number(size))) },
});

const errors = [];

const readers = new Map(); // channel id -> { decode(bytes) }
for (const [id, channel] of reader.channelsById) {
  const schema = reader.schemasById.get(channel.schemaId);
  if (!schema) {
    errors.push(`channel ${channel.topic}: no schema ${channel.schemaId}`);
    continue;
  }
  try {
    readers.set(id, makeDecoder({
      topic: channel.topic,
      schemaName: schema.name,
      schemaEncoding: schema.encoding,
      schemaData: schema.data,
      messageEncoding: channel.messageEncoding,
    }, errors));
  } catch (e) {
    errors.push(`schema ${schema.name}: ${e.message}`);
  }
}

const topics = {};
for await (const message of reader.readMessages({ validateCrcs: true })) {
  const channel = reader.channelsById.get(message.channelId);
  const t = (topics[channel.topic] ??= { messages: 0, decoded: 0, headers: new Set() });
  t.messages += 1;
  const decoder = readers.get(message.channelId);
  if (!decoder) continue;
  try {
    const sample = decoder.decode(message.data);
    t.decoded += 1;
    if (sample.header) t.headers.add(`${sample.header.robot}:${sample.header.seq}`);
    if (sample.header && BigInt(sample.header.stamp_ns) !== message.logTime &&
        !(sample.header.stamp_ns < 0 && message.logTime === 0n)) {
      errors.push(`${channel.topic}: log time ${message.logTime} is not the stamp`);
    }
  } catch (e) {
    if (errors.length < 20) errors.push(`${channel.topic}: ${e.message}`);
  }
}

const stats = reader.statistics;
const byTopic = {};
if (!stats) {
  errors.push("no statistics record");
} else {
  for (const [id, count] of stats.channelMessageCounts) {
    const topic = reader.channelsById.get(id).topic;
    byTopic[topic] = (byTopic[topic] ?? 0) + Number(count);
  }
  for (const [topic, t] of Object.entries(topics)) {
    if (byTopic[topic] !== t.messages) {
      errors.push(`${topic}: ${t.messages} messages read, statistics say ${byTopic[topic]}`);
    }
  }
  let read = 0;
  for (const t of Object.values(topics)) read += t.messages;
  if (BigInt(read) !== stats.messageCount) {
    errors.push(`${read} messages read, statistics say ${stats.messageCount}`);
  }
  if (stats.chunkCount !== reader.chunkIndexes.length) {
    errors.push(`${reader.chunkIndexes.length} chunk indexes, statistics say ${stats.chunkCount}`);
  }
}

const attachments = [];
for await (const a of reader.readAttachments({ validateCrcs: true })) {
  attachments.push({ name: a.name, mediaType: a.mediaType, bytes: a.data.length });
}
const metadata = {};
for await (const m of reader.readMetadata()) metadata[m.name] = Object.fromEntries(m.metadata);

const out = {
  library: reader.header.library,
  statistics: stats && {
    messages: Number(stats.messageCount),
    chunks: stats.chunkCount,
    channels: stats.channelCount,
    byTopic,
  },
  topics: Object.fromEntries(
    Object.entries(topics).map(([k, t]) => [
      k,
      { messages: t.messages, decoded: t.decoded, headers: t.headers.size },
    ]),
  ),
  attachments,
  metadata,
  errors,
};
console.log(JSON.stringify(out, null, 1));
await file.close();
process.exit(errors.length ? 1 : 0);
