#!/usr/bin/env node
// Reads one constellation MCAP recording with independent reference libraries (@mcap/core's stream and indexed
// readers, @foxglove/omgidl-parser + @foxglove/omgidl-serialization for the CDR payloads) and prints what it
// found as JSON on stdout. Any inconsistency is an error: message on stderr, exit code 1.
//
//   node read_recording.cjs FILE.mcap [--allow-truncated] [--dump TOPIC=field,field,...]...
//
// --allow-truncated  the file may end anywhere (a crashed recorder): the stream reader must read every complete
//                    record before the cut (CRCs of complete chunks still checked); no summary is required.
// --dump T=f1,f2     also print, for every message of topic T in file order, [log_time, f1, f2, ...].
'use strict';

const fs = require('fs');
const crypto = require('crypto');
const { McapStreamReader, McapIndexedReader } = require('@mcap/core');
const fzstd = require('fzstd');
const lz4js = require('lz4js');
const { parseIDL } = require('@foxglove/omgidl-parser');
const { MessageReader, MessageWriter } = require('@foxglove/omgidl-serialization');

class CheckError extends Error {}
function fail(msg) {
  throw new CheckError(msg);
}

const decompressHandlers = {
  zstd: (buf, size) => {
    const out = fzstd.decompress(buf);
    if (BigInt(out.byteLength) !== size) fail(`zstd chunk decompresses to ${out.byteLength} bytes, header says ${size}`);
    return out;
  },
  lz4: (buf, size) => {
    const out = lz4js.decompress(buf, Number(size));
    if (BigInt(out.byteLength) !== size) fail(`lz4 chunk decompresses to ${out.byteLength} bytes, header says ${size}`);
    return out;
  },
};

// CRC-32 (IEEE 802.3, as zlib and the MCAP spec use), written here so that the data-section CRC, which neither
// reader verifies, is checked by code that is not ours in C++ either.
const CRC_TABLE = (() => {
  const t = new Uint32Array(256);
  for (let n = 0; n < 256; n++) {
    let c = n;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    t[n] = c >>> 0;
  }
  return t;
})();
function crc32(bytes) {
  let c = 0xffffffff;
  for (let i = 0; i < bytes.length; i++) c = CRC_TABLE[(c ^ bytes[i]) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

// JSON-friendly copy of a decoded value: BigInt -> decimal string, typed arrays -> arrays.
function plain(v) {
  if (typeof v === 'bigint') return v.toString();
  if (ArrayBuffer.isView(v)) return Array.from(v, plain);
  if (Array.isArray(v)) return v.map(plain);
  if (v instanceof Map) return Object.fromEntries([...v].map(([k, x]) => [String(k), plain(x)]));
  if (v && typeof v === 'object') return Object.fromEntries(Object.entries(v).map(([k, x]) => [k, plain(x)]));
  return v;
}

function parseArgs(argv) {
  const args = { file: undefined, allowTruncated: false, dumps: new Map() };
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (a === '--allow-truncated') args.allowTruncated = true;
    else if (a === '--dump') {
      const spec = argv[++i] ?? '';
      const eq = spec.indexOf('=');
      if (eq <= 0) fail(`--dump wants TOPIC=field,...; got '${spec}'`);
      args.dumps.set(spec.slice(0, eq), spec.slice(eq + 1).split(',').filter((f) => f));
    } else if (a.startsWith('--')) fail(`unknown option ${a}`);
    else if (args.file === undefined) args.file = a;
    else fail(`unexpected argument ${a}`);
  }
  if (args.file === undefined) fail('usage: read_recording.cjs FILE.mcap [--allow-truncated] [--dump TOPIC=f1,f2]');
  return args;
}

// Schema id -> { schema, reader, writer }; a schema that does not parse, or whose root type (its name) is not among
// the parsed definitions, is an error.
function buildDecoder(schema) {
  if (schema.encoding !== 'omgidl') fail(`schema ${schema.id} '${schema.name}': encoding '${schema.encoding}', expected 'omgidl'`);
  if (schema.data.byteLength === 0) fail(`schema ${schema.id} '${schema.name}': empty data`);
  const text = new TextDecoder('utf-8', { fatal: true }).decode(schema.data);
  let defs;
  try {
    defs = parseIDL(text);
  } catch (e) {
    fail(`schema ${schema.id} '${schema.name}' does not parse with @foxglove/omgidl-parser: ${e.message}`);
  }
  let reader, writer;
  try {
    reader = new MessageReader(schema.name, defs);
    writer = new MessageWriter(schema.name, defs, { kind: 0x01 /* CDR_LE */ });
  } catch (e) {
    fail(`schema ${schema.id} '${schema.name}': ${e.message} (types: ${defs.map((d) => d.name).join(', ')})`);
  }
  return { schema, reader, writer, text };
}

// Decodes one message; then re-encodes the decoded value with the reference writer and requires the same bytes
// (allowing only trailing alignment padding to a multiple of 4, announced or not; see below), so that a field read
// at a wrong offset or a payload with extra/missing bytes cannot pass unnoticed.
const stats = { unannouncedPadding: {} };
function decode(dec, topic, msg) {
  const data = msg.data;
  const where = `topic ${topic}, sequence ${msg.sequence}, log time ${msg.logTime}`;
  if (data.byteLength < 4) fail(`${where}: payload of ${data.byteLength} bytes has no encapsulation header`);
  const kind = (data[0] << 8) | data[1];
  if (kind !== 0x0000 && kind !== 0x0001) {
    fail(`${where}: encapsulation kind 0x${kind.toString(16).padStart(4, '0')}, expected plain CDR (XCDR1 CDR_BE 0x0000 / CDR_LE 0x0001)`);
  }
  let value;
  try {
    value = dec.reader.readMessage(data);
  } catch (e) {
    fail(`${where}: does not decode as ${dec.schema.name} with @foxglove/omgidl-serialization: ${e.message}`);
  }
  if (kind === 0x0001) {
    let again;
    try {
      again = dec.writer.writeMessage(value);
    } catch (e) {
      fail(`${where}: decoded value does not re-encode: ${e.message}`);
    }
    const announced = data[3] & 0x03; // XCDR option bits: number of padding bytes at the end of the payload
    const ref = again.subarray(4);
    const body = data.subarray(4, data.byteLength - announced);
    const extra = body.byteLength - ref.byteLength;
    const startsWithRef = extra >= 0 && Buffer.compare(Buffer.from(body.subarray(0, ref.byteLength)), Buffer.from(ref)) === 0;
    if (extra === 0 && startsWithRef) {
      // exact
    } else if (announced === 0 && extra > 0 && extra <= 3 && data.byteLength % 4 === 0 && startsWithRef &&
               body.subarray(ref.byteLength).every((b) => b === 0)) {
      // RTPS pads a serialized payload to a multiple of 4 bytes; DDS-XTypes 1.3 wants that padding counted
      // in the options' two low bits, but these are 0: record it, it is not a decoding failure.
      stats.unannouncedPadding[topic] = (stats.unannouncedPadding[topic] ?? 0) + 1;
    } else {
      fail(`${where}: payload (${data.byteLength} bytes, options 0x${((data[2] << 8) | data[3]).toString(16).padStart(4, '0')}) differs from the reference re-encoding of its decoded value (${again.byteLength} bytes)`);
    }
  }
  return value;
}

function field(value, path) {
  let v = value;
  for (const p of path.split('.')) v = v == null ? undefined : v[p];
  return plain(v);
}

// ---- stream reader: whole file, in pieces, CRCs validated --------------------------------------------------
function readStream(file, bytes, allowTruncated) {
  const reader = new McapStreamReader({ validateCrcs: true, includeChunks: true, decompressHandlers });
  const out = {
    header: undefined, footer: undefined, dataEnd: undefined, statistics: undefined,
    schemas: new Map(), channels: new Map(), messages: [], recordCounts: {}, chunks: [], chunkIndexes: 0,
    complete: false, bytesRemaining: 0, dataEndOffset: undefined,
  };
  const piece = 64 * 1024;
  let inChunk = false;
  let offset = 0;
  for (;;) {
    if (offset < bytes.byteLength) {
      reader.append(bytes.subarray(offset, Math.min(offset + piece, bytes.byteLength)));
      offset = Math.min(offset + piece, bytes.byteLength);
    }
    let record;
    try {
      while ((record = reader.nextRecord()) !== undefined) {
        out.recordCounts[record.type] = (out.recordCounts[record.type] ?? 0) + 1;
        // includeChunks: a Chunk record comes first, then its Schema/Channel/Message records
        if (record.type !== 'Chunk' && record.type !== 'Schema' && record.type !== 'Channel' && record.type !== 'Message') inChunk = false;
        switch (record.type) {
          case 'Header': out.header = record; break;
          case 'Schema': {
            const prev = out.schemas.get(record.id);
            if (prev && (prev.name !== record.name || Buffer.compare(Buffer.from(prev.data), Buffer.from(record.data)) !== 0)) {
              fail(`schema id ${record.id} appears twice with different content`);
            }
            if (!prev) out.schemas.set(record.id, record);
            break;
          }
          case 'Channel': if (!out.channels.has(record.id)) out.channels.set(record.id, record); break;
          case 'Message':
            out.messages.push(record);
            if (inChunk) out.chunks[out.chunks.length - 1].messages++;
            break;
          case 'Chunk':
            out.chunks.push({ compression: record.compression, uncompressedSize: record.uncompressedSize, crc: record.uncompressedCrc, messages: 0 });
            inChunk = true;
            break;
          case 'ChunkIndex': out.chunkIndexes++; break;
          case 'DataEnd': out.dataEnd = record; break;
          case 'Statistics': out.statistics = record; break;
          case 'Footer': out.footer = record; break;
          default: break;
        }
      }
    } catch (e) {
      if (e instanceof CheckError) throw e;
      fail(`McapStreamReader (validateCrcs: true) failed after ${out.messages.length} messages: ${e.message}`);
    }
    if (reader.done() || offset >= bytes.byteLength) break;
  }
  out.complete = reader.done();
  out.bytesRemaining = reader.bytesRemaining();
  if (!out.complete && !allowTruncated) {
    fail(`McapStreamReader: the file ends before the footer and closing magic (${out.bytesRemaining} bytes left unparsed after ${out.messages.length} messages); it is truncated`);
  }
  return out;
}

// ---- indexed reader, from a file handle ----------------------------------------------------------------------
async function readIndexed(file) {
  const fh = await fs.promises.open(file, 'r');
  try {
    const readable = {
      size: async () => BigInt((await fh.stat()).size),
      read: async (offset, size) => {
        const buf = Buffer.alloc(Number(size));
        const { bytesRead } = await fh.read(buf, 0, buf.byteLength, Number(offset));
        if (bytesRead !== buf.byteLength) fail(`short read at ${offset}: ${bytesRead} of ${size} bytes`);
        return new Uint8Array(buf.buffer, buf.byteOffset, buf.byteLength);
      },
    };
    let reader;
    try {
      reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
    } catch (e) {
      fail(`McapIndexedReader.Initialize: ${e.message}`);
    }
    const messages = [];
    try {
      for await (const m of reader.readMessages({ validateCrcs: true })) messages.push(m);
    } catch (e) {
      fail(`McapIndexedReader.readMessages (validateCrcs: true) failed after ${messages.length} messages: ${e.message}`);
    }
    return { reader, messages };
  } finally {
    await fh.close();
  }
}

function topicOf(channels, m) {
  const ch = channels.get(m.channelId);
  if (!ch) fail(`message on unknown channel ${m.channelId}`);
  return ch.topic;
}

function messageKey(m) {
  return `${m.channelId}/${m.sequence}/${m.logTime}/${m.publishTime}/${crypto.createHash('sha256').update(m.data).digest('hex')}`;
}

async function main() {
  const args = parseArgs(process.argv.slice(2));
  const bytes = new Uint8Array(fs.readFileSync(args.file));
  const stream = readStream(args.file, bytes, args.allowTruncated);
  if (!stream.header) fail('no Header record');

  // Schemas and channels.
  const decoders = new Map();
  for (const s of stream.schemas.values()) decoders.set(s.id, buildDecoder(s));
  for (const ch of stream.channels.values()) {
    if (ch.messageEncoding !== 'cdr') fail(`channel ${ch.id} '${ch.topic}': message encoding '${ch.messageEncoding}', expected 'cdr'`);
    if (!decoders.has(ch.schemaId)) fail(`channel ${ch.id} '${ch.topic}' refers to schema ${ch.schemaId}, which the file does not define`);
  }

  // Decode every message read by the stream reader.
  const topics = {};
  const dumps = {};
  let tMin, tMax;
  for (const ch of stream.channels.values()) topics[ch.topic] = { count: 0, first: null, last: null };
  for (const [t] of args.dumps) dumps[t] = [];
  for (const m of stream.messages) {
    const ch = stream.channels.get(m.channelId);
    const value = decode(decoders.get(ch.schemaId), ch.topic, m);
    const entry = topics[ch.topic];
    const rec = { sequence: m.sequence, log_time: m.logTime.toString(), publish_time: m.publishTime.toString(), message: plain(value) };
    if (entry.count === 0) entry.first = rec;
    entry.last = rec;
    entry.count++;
    if (tMin === undefined || m.logTime < tMin) tMin = m.logTime;
    if (tMax === undefined || m.logTime > tMax) tMax = m.logTime;
    const fields = args.dumps.get(ch.topic);
    if (fields) dumps[ch.topic].push([m.logTime.toString(), ...fields.map((f) => field(value, f))]);
  }

  // Data-section CRC (from the leading magic up to, not including, the Data End record).
  let dataSectionCrc = null;
  if (stream.dataEnd && stream.footer) {
    // Data End (opcode 1 + length 8 + crc 4 = 13 bytes) ends where the summary starts, or else where the Footer
    // (29 bytes) and the closing magic (8 bytes) begin.
    const dataEndStart = stream.footer.summaryStart !== 0n ? Number(stream.footer.summaryStart) - 13 : bytes.byteLength - 8 - 29 - 13;
    if (bytes[dataEndStart] !== 0x0f) fail(`no Data End record at offset ${dataEndStart} (just before the summary start ${stream.footer.summaryStart})`);
    const computed = crc32(bytes.subarray(0, dataEndStart));
    dataSectionCrc = { stored: stream.dataEnd.dataSectionCrc, computed };
    if (stream.dataEnd.dataSectionCrc !== 0 && stream.dataEnd.dataSectionCrc !== computed) {
      fail(`data section CRC ${stream.dataEnd.dataSectionCrc} in Data End, computed ${computed}`);
    }
  }

  const streamCounts = Object.fromEntries(Object.entries(topics).map(([t, e]) => [t, e.count]));
  const result = {
    file: args.file,
    size: bytes.byteLength,
    header: { profile: stream.header.profile, library: stream.header.library },
    complete: stream.complete,
    bytes_unparsed: stream.bytesRemaining,
    records: stream.recordCounts,
    chunks: stream.chunks.map((c) => ({ compression: c.compression, uncompressed_size: c.uncompressedSize.toString(), crc: c.crc, messages: c.messages })),
    footer: stream.footer ? { summary_start: stream.footer.summaryStart.toString(), summary_offset_start: stream.footer.summaryOffsetStart.toString(), summary_crc: stream.footer.summaryCrc } : null,
    data_section_crc: dataSectionCrc,
    schemas: [...stream.schemas.values()].map((s) => ({ id: s.id, name: s.name, encoding: s.encoding, data_bytes: s.data.byteLength, data: decoders.get(s.id).text })),
    channels: [...stream.channels.values()].map((c) => ({
      id: c.id, topic: c.topic, schema_id: c.schemaId, schema_name: stream.schemas.get(c.schemaId).name,
      message_encoding: c.messageEncoding, metadata: Object.fromEntries(c.metadata),
    })),
    messages: stream.messages.length,
    // messages per topic whose payload ends in 1..3 zero bytes of alignment padding that the encapsulation
    // options do not announce (DDS-XTypes 1.3); decoding does not depend on it
    unannounced_padding: stats.unannouncedPadding,
    log_time: { start: tMin === undefined ? null : tMin.toString(), end: tMax === undefined ? null : tMax.toString() },
    counts: { stream: streamCounts, indexed: null },
    summary: null,
    statistics: null,
    topics,
    dumps,
  };

  // A file with a footer that points at a summary: read it again through the index, which must agree.
  const hasSummary = stream.footer !== undefined && stream.footer.summaryStart !== 0n;
  if (hasSummary) {
    const { reader, messages } = await readIndexed(args.file);
    const idx = {};
    for (const ch of reader.channelsById.values()) idx[ch.topic] = 0;
    for (const m of messages) idx[topicOf(reader.channelsById, m)]++;
    result.counts.indexed = idx;
    const topicsBoth = new Set([...Object.keys(idx), ...Object.keys(streamCounts)]);
    for (const t of topicsBoth) {
      if (idx[t] !== streamCounts[t]) fail(`topic ${t}: McapStreamReader read ${streamCounts[t]} messages, McapIndexedReader ${idx[t]}`);
    }
    // Same messages, byte for byte (the indexed reader yields log-time order, the stream reader file order).
    const a = stream.messages.map(messageKey).sort();
    const b = messages.map(messageKey).sort();
    for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) fail(`the two readers read different messages (first difference: ${a[i]} vs ${b[i]})`);
    // Log-time order of the indexed reader.
    for (let i = 1; i < messages.length; i++) {
      if (messages[i].logTime < messages[i - 1].logTime) fail(`McapIndexedReader.readMessages is not in log-time order at message ${i}`);
    }
    // Summary's schemas/channels are the data section's.
    for (const [id, s] of reader.schemasById) {
      const d = stream.schemas.get(id);
      if (!d || d.name !== s.name || d.encoding !== s.encoding || Buffer.compare(Buffer.from(d.data), Buffer.from(s.data)) !== 0) fail(`summary schema ${id} '${s.name}' differs from the data section's`);
    }
    for (const [id, c] of reader.channelsById) {
      const d = stream.channels.get(id);
      if (!d || d.topic !== c.topic || d.schemaId !== c.schemaId || d.messageEncoding !== c.messageEncoding ||
          JSON.stringify([...d.metadata].sort()) !== JSON.stringify([...c.metadata].sort())) fail(`summary channel ${id} '${c.topic}' differs from the data section's`);
    }
    if (reader.schemasById.size !== stream.schemas.size) fail(`summary has ${reader.schemasById.size} schemas, data section ${stream.schemas.size}`);
    if (reader.channelsById.size !== stream.channels.size) fail(`summary has ${reader.channelsById.size} channels, data section ${stream.channels.size}`);
    if (reader.chunkIndexes.length !== stream.chunks.length) fail(`summary has ${reader.chunkIndexes.length} chunk indexes, data section ${stream.chunks.length} chunks`);
    result.summary = {
      schemas: reader.schemasById.size,
      channels: reader.channelsById.size,
      chunk_indexes: reader.chunkIndexes.map((c) => ({
        offset: Number(c.chunkStartOffset), length: Number(c.chunkLength),
        start: c.messageStartTime.toString(), end: c.messageEndTime.toString(), compression: c.compression,
        compressed_size: c.compressedSize.toString(), uncompressed_size: c.uncompressedSize.toString(),
        message_index_channels: c.messageIndexOffsets.size,
      })),
      summary_offsets: [...reader.summaryOffsetsByOpcode.keys()],
      data_section_crc: reader.dataSectionCrc ?? 0,
    };
    const st = reader.statistics;
    if (st) {
      const perTopic = {};
      for (const [cid, n] of st.channelMessageCounts) {
        const ch = reader.channelsById.get(cid);
        if (!ch) fail(`statistics count for unknown channel ${cid}`);
        perTopic[ch.topic] = Number(n);
      }
      result.statistics = {
        message_count: Number(st.messageCount), schema_count: st.schemaCount, channel_count: st.channelCount,
        attachment_count: st.attachmentCount, metadata_count: st.metadataCount, chunk_count: st.chunkCount,
        message_start_time: st.messageStartTime.toString(), message_end_time: st.messageEndTime.toString(),
        channel_message_counts: perTopic,
      };
      const s = result.statistics;
      if (s.message_count !== stream.messages.length) fail(`statistics message_count ${s.message_count}, file has ${stream.messages.length} messages`);
      if (s.schema_count !== stream.schemas.size) fail(`statistics schema_count ${s.schema_count}, file has ${stream.schemas.size}`);
      if (s.channel_count !== stream.channels.size) fail(`statistics channel_count ${s.channel_count}, file has ${stream.channels.size}`);
      if (s.chunk_count !== stream.chunks.length) fail(`statistics chunk_count ${s.chunk_count}, file has ${stream.chunks.length}`);
      if (stream.messages.length > 0 && (st.messageStartTime !== tMin || st.messageEndTime !== tMax)) {
        fail(`statistics time range ${st.messageStartTime}..${st.messageEndTime}, messages span ${tMin}..${tMax}`);
      }
      for (const [t, n] of Object.entries(streamCounts)) {
        if ((perTopic[t] ?? 0) !== n) fail(`statistics count for ${t} is ${perTopic[t] ?? 0}, file has ${n}`);
      }
    }
  }
  // (a file without a summary is valid MCAP: summary, statistics and indexed counts stay null; the caller decides)

  process.stdout.write(JSON.stringify(result, null, 1) + '\n');
}

main().catch((e) => {
  const known = e instanceof CheckError;
  process.stderr.write(`read_recording: ${process.argv[2] ?? ''}: ${known ? '' : 'unexpected error: '}${e.message}\n`);
  if (!known && e.stack) process.stderr.write(e.stack + '\n');
  process.exit(1);
});
