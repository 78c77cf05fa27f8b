// Reads an MCAP file with the standard reader (@mcap/core) and prints what it found as JSON:
// schemas, channels (with metadata) and message counts per channel, from the indexed reader
// (summary + chunk indexes) and from the stream reader (every record, front to back).
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { open, readFile } from "node:fs/promises";

const path = process.argv[2];
if (!path) {
  console.error("usage: node read_mcap.mjs FILE.mcap");
  process.exit(2);
}

const handle = await open(path, "r");
const readable = {
  size: async () => BigInt((await handle.stat()).size),
  read: async (offset, length) => {
    const buf = new Uint8Array(Number(length));
    await handle.read(buf, 0, Number(length), Number(offset));
    return buf;
  },
};
const indexed = await McapIndexedReader.Initialize({ readable });
const indexedCounts = {};
let indexedTotal = 0;
for await (const msg of indexed.readMessages()) {
  indexedCounts[msg.channelId] = (indexedCounts[msg.channelId] ?? 0) + 1;
  indexedTotal++;
}
await handle.close();

const stream = new McapStreamReader({ validateCrcs: true });
stream.append(await readFile(path));
const streamCounts = {};
let streamTotal = 0;
const payloadSizes = [];
for (let rec; (rec = stream.nextRecord()); ) {
  if (rec.type === "Message") {
    streamCounts[rec.channelId] = (streamCounts[rec.channelId] ?? 0) + 1;
    payloadSizes.push(rec.data.byteLength);
    streamTotal++;
  }
}
if (!stream.done()) throw new Error("stream reader did not reach the end of the file");

console.log(JSON.stringify({
  schemas: [...indexed.schemasById.values()].map((s) => ({ id: s.id, name: s.name, encoding: s.encoding, bytes: s.data.byteLength })),
  channels: [...indexed.channelsById.values()].map((c) => ({ id: c.id, topic: c.topic, schemaId: c.schemaId, messageEncoding: c.messageEncoding, metadata: Object.fromEntries(c.metadata) })),
  statistics: indexed.statistics ? { messageCount: Number(indexed.statistics.messageCount), channelCount: indexed.statistics.channelCount, schemaCount: indexed.statistics.schemaCount } : null,
  chunkCount: indexed.chunkIndexes.length,
  indexedTotal, indexedCounts, streamTotal, streamCounts, payloadSizes,
}));
