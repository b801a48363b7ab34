// Reads an MCAP file with @mcap/core's McapStreamReader, feeding it in pieces as a live
// stream would, and prints one JSON line: messages read, topics, and whether it ended cleanly.
import { McapStreamReader } from "@mcap/core";
import { readFileSync } from "node:fs";

const data = readFileSync(process.argv[2]);
const reader = new McapStreamReader({ validateCrcs: true });
const channels = new Map();
const topics = {};
let messages = 0;
let footer = false;
let error = null;
try {
  for (let off = 0; off < data.length; off += 4096) {
    reader.append(data.subarray(off, Math.min(off + 4096, data.length)));
    for (let rec; (rec = reader.nextRecord()); ) {
      if (rec.type === "Channel") channels.set(rec.id, rec.topic);
      else if (rec.type === "Message") {
        messages += 1;
        const t = channels.get(rec.channelId);
        topics[t] = (topics[t] ?? 0) + 1;
        JSON.parse(new TextDecoder().decode(rec.data));
      } else if (rec.type === "Footer") footer = true;
    }
  }
} catch (e) {
  error = String(e.message ?? e);
}
console.log(JSON.stringify({ messages, topics, footer, done: reader.done(), error }));
