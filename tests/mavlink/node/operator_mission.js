#!/usr/bin/env node
// The operator's ground station (node-mavlink, not staygo's codec) on one link of
// `staygo vehicle --listen A --listen B`: it uploads the operator's mission as QGroundControl
// does (MISSION_COUNT, a MISSION_ITEM_INT per MISSION_REQUEST_INT / MISSION_REQUEST, done at
// MISSION_ACK) and prints "uploaded"; when a line "download" comes on stdin it downloads the
// vehicle's mission (MISSION_REQUEST_LIST, MISSION_REQUEST_INT per item, MISSION_ACK), writes it
// as JSON and exits. System 255, component 190, a GCS HEARTBEAT once a second.
// Usage: node operator_mission.js HOST PORT MISSION.json OUT.json
'use strict';
const fs = require('fs');
const readline = require('readline');
const gcsLink = require('./gcs_link');

const [host, port, missionFile, outFile] = process.argv.slice(2);
if (!outFile) {
  console.error('usage: node operator_mission.js HOST PORT MISSION.json OUT.json');
  process.exit(2);
}
const { REGISTRY, SYSID, common } = gcsLink;
const mission = JSON.parse(fs.readFileSync(missionFile, 'utf8'));
const { socket, send, heartbeat, reader } = gcsLink.open(host, port);

const state = { phase: 'upload', at: 0, count: null, items: [] };
function sendCount() {
  state.at = Date.now();
  const c = new common.MissionCount();
  c.targetSystem = 1; c.targetComponent = 1; c.count = mission.length; c.missionType = 0;
  send(c);
}
function sendItem(i) {
  const it = mission[i];
  const m = new common.MissionItemInt();
  m.targetSystem = 1; m.targetComponent = 1; m.seq = i; m.frame = it.frame;
  m.command = it.command; m.current = 0; m.autocontinue = 1;
  m.param1 = it.param1; m.param2 = it.param2; m.param3 = it.param3; m.param4 = it.param4;
  m.x = it.x; m.y = it.y; m.z = it.z; m.missionType = 0;
  send(m);
}
function ask() {
  state.at = Date.now();
  if (state.count === null) {
    const r = new common.MissionRequestList();
    r.targetSystem = 1; r.targetComponent = 1; r.missionType = 0;
    send(r);
  } else {
    const r = new common.MissionRequestInt();
    r.targetSystem = 1; r.targetComponent = 1; r.seq = state.items.length; r.missionType = 0;
    send(r);
  }
}
setInterval(() => {
  heartbeat();
  if (state.phase === 'upload' && Date.now() - state.at > 1500) sendCount();
  if (state.phase === 'download' && Date.now() - state.at > 1500) ask();
}, 1000);
socket.on('connect', () => {
  heartbeat();
  setTimeout(sendCount, 1500);  // the vehicle has seen our HEARTBEAT: it routes to us
});
readline.createInterface({ input: process.stdin }).on('line', (line) => {
  if (line.trim() === 'download' && state.phase === 'uploaded') {
    state.phase = 'download';
    ask();
  }
});

reader.on('data', (packet) => {
  const h = packet.header;
  const clazz = REGISTRY[h.msgid];
  if (!clazz || h.compid !== 1) return;  // the autopilot's answers only
  const d = packet.protocol.data(packet.payload, clazz);
  if (d.targetSystem !== undefined && d.targetSystem !== SYSID) return;
  if (state.phase === 'upload' && (h.msgid === 51 || h.msgid === 40)) {  // MISSION_REQUEST(_INT)
    state.at = Date.now();
    if (d.seq < mission.length) sendItem(d.seq);
  } else if (state.phase === 'upload' && h.msgid === 47) {  // MISSION_ACK
    if (d.type === 0) {
      state.phase = 'uploaded';
      console.log('uploaded');
    } else {
      console.log('refused ' + d.type);
      process.exit(1);
    }
  } else if (state.phase === 'download' && h.msgid === 44 && state.count === null) {
    state.count = d.count;
    ask();
  } else if (state.phase === 'download' && h.msgid === 73 && d.seq === state.items.length) {
    state.items.push({ seq: d.seq, command: d.command, frame: d.frame, x: d.x, y: d.y, z: d.z,
                       param1: d.param1, param2: d.param2, param3: d.param3, param4: d.param4 });
    if (state.items.length === state.count) {
      const ack = new common.MissionAck();
      ack.targetSystem = 1; ack.targetComponent = 1; ack.type = 0; ack.missionType = 0;
      send(ack);
      fs.writeFileSync(outFile, JSON.stringify(state.items));
      console.log('downloaded');
      process.exit(0);
    } else {
      ask();
    }
  }
});
socket.on('error', (e) => {
  console.error('operator: ' + e.message);
  process.exit(1);
});
