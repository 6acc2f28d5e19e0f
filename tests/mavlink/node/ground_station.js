#!/usr/bin/env node
// An independent ground station (node-mavlink, not staygo's codec) on one link of
// `staygo vehicle --listen A --listen B`: it sends a GCS HEARTBEAT once a second as system 255,
// component 190 (Mission Planner's ids), records what it hears, and once it has seen a
// STATUSTEXT from component 191 (staygo, flying on the other link) downloads the vehicle's
// mission as a ground station does (MISSION_REQUEST_LIST, MISSION_REQUEST_INT per item,
// MISSION_ACK), while staygo flies. On SIGTERM it writes what it saw as JSON and exits.
// Usage: node ground_station.js HOST PORT OUT.json
'use strict';
const fs = require('fs');
const gcsLink = require('./gcs_link');

const [host, port, outFile] = process.argv.slice(2);
if (!outFile) {
  console.error('usage: node ground_station.js HOST PORT OUT.json');
  process.exit(2);
}
const { REGISTRY, SYSID, common } = gcsLink;
const seen = { heartbeats: [], statustexts: [], named_values: [], download: null, foreign: [] };
const { socket, send, heartbeat, reader } = gcsLink.open(host, port);

// The mission download: one request outstanding, resent after 1.5 s.
const download = { started: false, count: null, items: [], asked: null, at: 0, done: false };
function ask() {
  download.at = Date.now();
  if (download.count === null) {
    const r = new common.MissionRequestList();
    r.targetSystem = 1; r.targetComponent = 1; r.missionType = 0;
    send(r);
  } else {
    const r = new common.MissionRequestInt();
    r.targetSystem = 1; r.targetComponent = 1; r.seq = download.items.length; r.missionType = 0;
    send(r);
  }
}
function startDownload() {
  if (download.started) return;
  download.started = true;
  ask();
}
setInterval(() => {
  heartbeat();
  if (download.started && !download.done && Date.now() - download.at > 1500) ask();
}, 1000);
socket.on('connect', () => {
  heartbeat();
  console.log('connected');
});

reader.on('data', (packet) => {
  const h = packet.header;
  const clazz = REGISTRY[h.msgid];
  if (!clazz) return;
  const d = packet.protocol.data(packet.payload, clazz);
  const from = { sysid: h.sysid, compid: h.compid };
  switch (h.msgid) {
    case 0:
      seen.heartbeats.push({ ...from, type: d.type, autopilot: d.autopilot });
      break;
    case 253: {
      const text = String(d.text).replace(/\0+$/, '');
      seen.statustexts.push({ ...from, severity: d.severity, text });
      if (h.compid === 191) startDownload();
      break;
    }
    case 251:
      seen.named_values.push(
          { ...from, name: String(d.name).replace(/\0+$/, ''), value: d.value });
      break;
    case 44:  // MISSION_COUNT
      if (d.targetSystem !== SYSID) { seen.foreign.push({ msgid: h.msgid, target: d.targetSystem }); break; }
      if (download.started && download.count === null) {
        download.count = d.count;
        ask();
      }
      break;
    case 73:  // MISSION_ITEM_INT
      if (d.targetSystem !== SYSID) { seen.foreign.push({ msgid: h.msgid, target: d.targetSystem }); break; }
      if (download.count !== null && !download.done && d.seq === download.items.length) {
        download.items.push({ seq: d.seq, command: d.command, frame: d.frame, x: d.x, y: d.y,
                              z: d.z, param1: d.param1, param2: d.param2, param3: d.param3,
                              param4: d.param4, autocontinue: d.autocontinue });
        if (download.items.length === download.count) {
          const ack = new common.MissionAck();
          ack.targetSystem = 1; ack.targetComponent = 1; ack.type = 0; ack.missionType = 0;
          send(ack);
          download.done = true;
          seen.download = { count: download.count, items: download.items };
        } else {
          ask();
        }
      }
      break;
    case 77:  // COMMAND_ACK: the ones staygo's commands get must not come here
    case 51:  // MISSION_REQUEST_INT: staygo's upload
    case 47:  // MISSION_ACK
      seen.foreign.push({ msgid: h.msgid, target: d.targetSystem, compid: d.targetComponent });
      break;
    default:
      break;
  }
});

function finish() {
  fs.writeFileSync(outFile, JSON.stringify(seen));
  process.exit(0);
}
process.on('SIGTERM', finish);
socket.on('error', (e) => {
  console.error('ground station: ' + e.message);
  finish();
});
