// node check.mjs FILE... : reads each MCAP file twice with the official reader @mcap/core,
// as a stream with CRC validation and through its index (summary, chunk and message indexes),
// and prints one JSON line per file. Exit code 1 if any file fails.
import { readFileSync } from "node:fs";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";
import { decompress as zstdDecompress } from "fzstd";
import lz4 from "lz4js";

const decompressHandlers = {
  zstd: (buffer, size) => zstdDecompress(buffer, new Uint8Array(Number(size))),
  lz4: (buffer, size) => Uint8Array.from(lz4.decompress(buffer, Number(size))),
};

let failed = 0;
for (const file of process.argv.slice(2)) {
  try {
    const data = readFileSync(file);
    const stream = new McapStreamReader({ validateCrcs: true, decompressHandlers });
    stream.append(new Uint8Array(data.buffer, data.byteOffset, data.byteLength));
    let streamMessages = 0;
    let record;
    while ((record = stream.nextRecord()) !== undefined) {
      if (record.type === "Message") streamMessages++;
    }
    if (!stream.done()) throw new Error("stream reader did not reach the footer");

    const readable = {
      size: async () => BigInt(data.byteLength),
      read: async (offset, length) => new Uint8Array(data.buffer, data.byteOffset + Number(offset), Number(length)),
    };
    const indexed = await McapIndexedReader.Initialize({ readable, decompressHandlers });
    let indexedMessages = 0;
    const topics = {};
    for await (const m of indexed.readMessages()) {
      indexedMessages++;
      const topic = indexed.channelsById.get(m.channelId).topic;
      topics[topic] = (topics[topic] ?? 0) + 1;
    }
    const schemas = [...indexed.schemasById.values()].map((s) => ({ name: s.name, encoding: s.encoding }));
    console.log(JSON.stringify({
      file, ok: true, streamMessages, indexedMessages,
      statisticsMessages: Number(indexed.statistics?.messageCount ?? -1),
      chunks: indexed.chunkIndexes.length, topics, schemas,
      library: indexed.header.library,
    }));
  } catch (e) {
    failed++;
    console.log(JSON.stringify({ file, ok: false, error: String(e?.message ?? e) }));
  }
}
process.exit(failed > 0 ? 1 : 0);
