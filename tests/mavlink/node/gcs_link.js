// A ground station's link (node-mavlink, not staygo's codec) to one port of `staygo vehicle`:
// system 255, component 190 (Mission Planner's ids), a GCS HEARTBEAT on send_heartbeat(), and the
// parsed packets from the vehicle. Shared by ground_station.js and operator_mission.js.
'use strict';
const net = require('net');
const { MavLinkPacketSplitter, MavLinkPacketParser, MavLinkProtocolV2, minimal, common } =
    require('node-mavlink');

const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };
const SYSID = 255, COMPID = 190;

function open(host, port) {
  const proto = new MavLinkProtocolV2(SYSID, COMPID);
  let seq = 0;
  const socket = net.connect({ host, port: Number(port) });
  const send = (msg) => socket.write(proto.serialize(msg, seq++ & 0xff));
  const heartbeat = () => {
    const hb = new minimal.Heartbeat();
    hb.type = 6;          // MAV_TYPE_GCS
    hb.autopilot = 8;     // MAV_AUTOPILOT_INVALID
    hb.baseMode = 0;
    hb.customMode = 0;
    hb.systemStatus = 4;  // MAV_STATE_ACTIVE
    hb.mavlinkVersion = 3;
    send(hb);
  };
  const reader = socket.pipe(new MavLinkPacketSplitter()).pipe(new MavLinkPacketParser());
  return { socket, send, heartbeat, reader };
}

module.exports = { open, REGISTRY, SYSID, COMPID, common };
