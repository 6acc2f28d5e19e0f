#!/usr/bin/env node
// Cross-checks staygo's MAVLink codec against node-mavlink, an independent implementation:
//  (a) frames staygo encoded (random fields) are decoded by node-mavlink, every field checked;
//  (b) random messages node-mavlink encodes (v2, and v1 where possible) are decoded by staygo
//      (tests/mavlink/helpers/mavlink_vectors check), every field checked there.
// Usage: node crosscheck.js PATH/TO/mavlink_vectors
'use strict';
const { execFileSync } = require('child_process');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { PassThrough } = require('stream');
const { MavLinkProtocolV1, MavLinkProtocolV2, createMavLinkStream, minimal, common } =
    require('node-mavlink');

const helper = process.argv[2];
if (!helper) {
  console.error('usage: node crosscheck.js MAVLINK_VECTORS');
  process.exit(2);
}
const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };
const IDS = [0, 1, 11, 20, 21, 22, 23, 32, 33, 40, 41, 42, 43, 44, 45, 46, 47, 51, 73, 75, 76, 77, 84, 85, 86, 87, 242, 245, 251, 253];
const N = 400;

function fail(msg) {
  console.error('FAIL: ' + msg);
  process.exitCode = 1;
}

function same(field, got, want) {
  const t = field.type;
  if (t.startsWith('char')) return String(got).replace(/\0+$/, '') === want;
  if (Array.isArray(want)) {
    return Array.isArray(got) && got.length === want.length &&
        want.every((w, i) => Number(got[i]) === w);
  }
  if (t.includes('64')) return String(got) === String(want);
  return Number(got) === want;
}

async function decodeWithNode(bytes) {
  const input = new PassThrough();
  const reader = createMavLinkStream(input);
  const packets = [];
  reader.on('data', (p) => packets.push(p));
  const done = new Promise((resolve) => reader.on('end', resolve));
  input.end(bytes);
  await done;
  return packets;
}

async function partA() {
  const out = execFileSync(helper, ['gen', String(N), '12345'], { encoding: 'utf8' });
  const lines = out.trim().split('\n');
  const expected = lines.map((l) => JSON.parse(l.slice(l.indexOf(' ') + 1)));
  const stream = Buffer.concat(lines.map((l) => Buffer.from(l.slice(0, l.indexOf(' ')), 'hex')));
  const packets = await decodeWithNode(stream);
  if (packets.length !== expected.length) {
    fail(`node-mavlink decoded ${packets.length} of ${expected.length} staygo frames`);
  }
  let checked = 0;
  packets.forEach((p, i) => {
    const e = expected[i];
    if (!e) return;
    const h = p.header;
    if (h.msgid !== e.msgid || h.sysid !== e.sysid || h.compid !== e.compid || h.seq !== e.seq) {
      fail(`frame ${i}: header ${JSON.stringify(h)} vs ${JSON.stringify(e)}`);
      return;
    }
    const clazz = REGISTRY[h.msgid];
    const data = p.protocol.data(p.payload, clazz);
    for (const f of clazz.FIELDS) {
      if (!(f.source in e.fields)) {
        fail(`frame ${i} ${e.name}: staygo does not have field ${f.source}`);
        continue;
      }
      if (!same(f, data[f.name], e.fields[f.source])) {
        fail(`frame ${i} ${e.name}.${f.source}: node ${data[f.name]} staygo ${
            JSON.stringify(e.fields[f.source])}`);
      }
      ++checked;
    }
  });
  console.log(`(a) node-mavlink decoded ${packets.length} staygo frames, ${checked} fields checked`);
}

// SplitMix64 in BigInt: deterministic random values without extra packages.
let state = 0x5EEDn;
function next() {
  state = (state + 0x9E3779B97F4A7C15n) & 0xFFFFFFFFFFFFFFFFn;
  let z = state;
  z = ((z ^ (z >> 30n)) * 0xBF58476D1CE4E5B9n) & 0xFFFFFFFFFFFFFFFFn;
  z = ((z ^ (z >> 27n)) * 0x94D049BB133111EBn) & 0xFFFFFFFFFFFFFFFFn;
  return z ^ (z >> 31n);
}
function randomScalar(type) {
  const x = next();
  if (x % 4n === 0n) return type.includes('64') ? 0n : 0;
  const bits = { int8_t: 8, uint8_t: 8, int16_t: 16, uint16_t: 16, int32_t: 32, uint32_t: 32,
                 int64_t: 64, uint64_t: 64 };
  const base = type.replace(/\[\]$/, '').replace('_mavlink_version', '');
  if (base === 'float') {
    const u = Number(x >> 11n) / 2 ** 53;
    return Math.fround((u - 0.5) * 10 ** (Number(x % 12n) - 4));
  }
  const n = BigInt(bits[base]);
  let v = (x >> 8n) & ((1n << n) - 1n);
  if (base.startsWith('int') && v >= (1n << (n - 1n))) v -= 1n << n;
  return n === 64n ? v : Number(v);
}
function randomValue(f) {
  if (f.type.startsWith('char')) {
    const len = Number(next() % BigInt(f.length + 1));
    let s = '';
    for (let i = 0; i < len; ++i) s += String.fromCharCode(32 + Number(next() % 95n));
    return s;
  }
  if (f.length > 0) return Array.from({ length: f.length }, () => randomScalar(f.type));
  return randomScalar(f.type);
}
function jsonValue(v) {
  if (typeof v === 'bigint') return String(v);
  return v;
}

function partB() {
  const lines = [];
  for (let i = 0; i < N; ++i) {
    const id = IDS[Number(next() % BigInt(IDS.length))];
    const clazz = REGISTRY[id];
    const msg = new clazz();
    const v1 = next() % 4n === 0n;  // every id here is below 256
    const fields = {};
    for (const f of clazz.FIELDS) {
      let v = randomValue(f);
      if (v1 && f.extension) v = f.length > 0 ? v.map(() => 0) : (f.type.includes('64') ? 0n : 0);
      msg[f.name] = v;
      fields[f.source] = jsonValue(v);
    }
    const sysid = Number(next() % 256n), compid = Number(next() % 256n), seq = i % 256;
    const proto = v1 ? new MavLinkProtocolV1(sysid, compid) : new MavLinkProtocolV2(sysid, compid);
    const bytes = proto.serialize(msg, seq);
    lines.push(bytes.toString('hex') + ' ' +
               JSON.stringify({ msgid: id, sysid, compid, seq, fields }));
  }
  const file = path.join(fs.mkdtempSync(path.join(os.tmpdir(), 'staygo-mav-')), 'node.txt');
  fs.writeFileSync(file, lines.join('\n') + '\n');
  try {
    const out = execFileSync(helper, ['check', file], { encoding: 'utf8' });
    console.log('(b) staygo ' + out.trim());
  } catch (e) {
    fail('(b) staygo check failed:\n' + (e.stdout || '') + (e.stderr || ''));
  }
  fs.rmSync(path.dirname(file), { recursive: true, force: true });
}

(async () => {
  await partA();
  partB();
  if (process.exitCode) console.error('cross-check FAILED');
  else console.log('cross-check passed');
})();
