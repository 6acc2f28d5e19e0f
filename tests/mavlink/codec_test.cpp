#include "mavlink/codec.hpp"

#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cstring>
#include <map>
#include <string>

#include "field_json.hpp"

namespace staygo::mavlink {
namespace {

using testing::random_any_message;
using testing::same_fields;

TEST(Crc, KnownVectors) {
  // CRC-16/MCRF4XX check value (the "123456789" catalogue vector) and the empty input.
  const std::string check = "123456789";
  EXPECT_EQ(crc_x25(std::span(reinterpret_cast<const uint8_t*>(check.data()), check.size())),
            0x6F91);
  EXPECT_EQ(crc_x25({}), 0xFFFF);
}

TEST(Crc, MatchesBitwiseDefinition) {
  // Second method: the reflected polynomial 0x8408, bit by bit.
  SplitMix64 rng(7);
  for (int n = 0; n < 200; ++n) {
    std::vector<uint8_t> data(rng.next() % 64);
    for (auto& b : data) b = static_cast<uint8_t>(rng.next());
    uint16_t crc = 0xFFFF;
    for (uint8_t b : data) {
      crc ^= b;
      for (int k = 0; k < 8; ++k) crc = (crc & 1) ? (crc >> 1) ^ 0x8408 : crc >> 1;
    }
    EXPECT_EQ(crc_x25(data), crc);
  }
}

TEST(MessageInfo, CrcExtraAndLengthsMatchPublishedValues) {
  // CRC_EXTRA and lengths as published in the generated MAVLink C headers (common dialect).
  struct Known {
    uint8_t crc_extra, min_len, max_len;
  };
  const std::map<uint32_t, Known> known{
      {0, {50, 9, 9}},
      {1, {124, 31, 43}},
      {11, {89, 6, 6}},
      {32, {185, 28, 28}},
      {33, {104, 28, 28}},
      {46, {11, 2, 2}},
      {75, {158, 35, 35}},
      {76, {152, 33, 33}},
      {77, {143, 3, 10}},
      {84, {143, 53, 53}},
      {85, {140, 51, 51}},
      {86, {5, 53, 53}},
      {87, {150, 51, 51}},
      {242, {104, 52, 60}},
      {245, {130, 2, 2}},
      {251, {170, 18, 18}},
      {253, {83, 51, 54}},
      // the parameter protocol
      {20, {214, 20, 20}},
      {21, {159, 2, 2}},
      {22, {220, 25, 25}},
      {23, {168, 23, 23}},
      // the mission protocol
      {40, {230, 4, 5}},
      {41, {28, 4, 4}},
      {42, {28, 2, 18}},
      {43, {132, 2, 3}},
      {44, {221, 4, 9}},
      {45, {232, 2, 3}},
      {47, {153, 3, 8}},
      {51, {196, 4, 5}},
      {73, {38, 37, 38}},
  };
  ASSERT_EQ(all_message_info().size(), known.size());
  for (const MessageInfo& info : all_message_info()) {
    SCOPED_TRACE(info.name);
    ASSERT_TRUE(known.count(info.id));
    EXPECT_EQ(info.crc_extra, known.at(info.id).crc_extra);
    EXPECT_EQ(info.min_len, known.at(info.id).min_len);
    EXPECT_EQ(info.max_len, known.at(info.id).max_len);
  }
}

TEST(Encode, HeartbeatWireLayout) {
  Heartbeat hb;
  hb.type = 2;
  hb.autopilot = 3;
  hb.base_mode = 0x59;
  hb.custom_mode = 0x04030201;
  hb.system_status = 3;
  hb.mavlink_version = 3;
  const auto f = encode(hb, 1, 1, 7);
  ASSERT_EQ(f.size(), 10u + 9 + 2);
  EXPECT_EQ(f[0], 0xFD);
  EXPECT_EQ(f[1], 9);
  EXPECT_EQ(f[4], 7);
  // custom_mode (uint32) first, then the uint8 fields in declaration order.
  const std::vector<uint8_t> payload(f.begin() + 10, f.begin() + 19);
  EXPECT_EQ(payload, (std::vector<uint8_t>{1, 2, 3, 4, 2, 3, 0x59, 3, 3}));
}

TEST(Encode, TruncatesTrailingZerosAndDecodeExtends) {
  CommandAck ack;
  ack.command = cmd::nav_takeoff;
  ack.result = static_cast<uint8_t>(MavResult::accepted);
  auto f = encode(ack, 1, 1, 0);
  EXPECT_EQ(f[1], 1);  // command=22 low byte; the zero high byte and result are trailing zeros
  Parser p;
  p.feed(f);
  auto fr = p.next();
  ASSERT_TRUE(fr);
  EXPECT_EQ(fr->payload.size(), 1u);
  auto m = decode(*fr);
  ASSERT_TRUE(m);
  EXPECT_EQ(std::get<CommandAck>(*m).command, cmd::nav_takeoff);
  EXPECT_EQ(std::get<CommandAck>(*m).result_param2, 0);

  Heartbeat zero;
  zero.mavlink_version = 0;
  EXPECT_EQ(encode(zero, 1, 1, 0)[1], 1);  // one byte always stays
}

// PARAM_VALUE on the wire (fields sorted by type size, as mavgen does): float value, uint16
// count, uint16 index, char[16] id, uint8 type. An id of exactly 16 chars has no NUL and comes
// back whole; a shorter one stops at its NUL.
TEST(Encode, ParamValueWireLayoutAndSixteenCharIds) {
  ParamValue v;
  v.param_id = make_param_id("WPNAV_SPEED");
  v.param_value = 1000.0f;
  v.param_type = static_cast<uint8_t>(MavParamType::real32);
  v.param_count = 0x0102;
  v.param_index = 0xFFFF;
  const auto f = encode(v, 1, 1, 0);
  ASSERT_EQ(f.size(), 10u + 25 + 2);
  const uint8_t* p = f.data() + 10;
  float value = 0;
  std::memcpy(&value, p, 4);
  EXPECT_EQ(value, 1000.0f);
  EXPECT_EQ(p[4], 0x02);
  EXPECT_EQ(p[5], 0x01);
  EXPECT_EQ(p[6], 0xFF);
  EXPECT_EQ(p[7], 0xFF);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(p + 8), 11), "WPNAV_SPEED");
  EXPECT_EQ(p[8 + 11], 0);
  EXPECT_EQ(p[24], 9);

  ParamRequestRead r;
  r.param_id = make_param_id("ABCDEFGHIJKLMNOPQ");  // 17: the 17th is cut
  EXPECT_EQ(param_id_string(r.param_id), "ABCDEFGHIJKLMNOP");
  Parser parser;
  parser.feed(encode(r, 255, 190, 3));
  auto fr = parser.next();
  ASSERT_TRUE(fr);
  auto m = decode(*fr);
  ASSERT_TRUE(m);
  const auto& back = std::get<ParamRequestRead>(*m);
  EXPECT_EQ(param_id_string(back.param_id), "ABCDEFGHIJKLMNOP");
  EXPECT_EQ(back.param_index, -1);
  EXPECT_EQ(param_id_string(make_param_id("")), "");
}

TEST(Encode, V1FramesParseWithoutExtensions) {
  StatusText st;
  st.severity = 6;
  st.set_text("Arming motors");
  st.id = 5;  // extension: not carried by MAVLink 1
  const auto f = encode(st, 9, 8, 200, Version::v1);
  EXPECT_EQ(f[0], 0xFE);
  EXPECT_EQ(f[1], 51);
  Parser p;
  p.feed(f);
  auto fr = p.next();
  ASSERT_TRUE(fr);
  EXPECT_EQ(fr->version, 1);
  EXPECT_EQ(fr->sysid, 9);
  EXPECT_EQ(fr->compid, 8);
  EXPECT_EQ(fr->seq, 200);
  auto m = decode(*fr);
  ASSERT_TRUE(m);
  EXPECT_EQ(std::get<StatusText>(*m).text_string(), "Arming motors");
  EXPECT_EQ(std::get<StatusText>(*m).id, 0);
}

TEST(Parser, SkipsSignedFramesAndUnknownIds) {
  // A signed frame: incompat 0x01, valid CRC, 13 signature bytes.
  auto signed_frame = encode(Heartbeat{}, 1, 1, 0);
  signed_frame[2] = kIncompatSigned;
  const uint16_t crc =
      crc_accumulate(find_message_info(0)->crc_extra,
                     crc_x25(std::span(signed_frame).subspan(1, signed_frame.size() - 3)));
  signed_frame[signed_frame.size() - 2] = static_cast<uint8_t>(crc & 0xFF);
  signed_frame[signed_frame.size() - 1] = static_cast<uint8_t>(crc >> 8);
  signed_frame.insert(signed_frame.end(), kSignatureLen, 0xFD);  // signature full of markers

  std::vector<uint8_t> unknown = {0xFD, 2, 0, 0, 0, 1, 1, 0x39, 0x30, 0, 7, 7, 0xAA, 0xBB};
  MissionItemReached reached;
  reached.seq = 42;
  const auto good = encode(reached, 1, 1, 3);

  Parser p;
  p.feed(signed_frame);
  p.feed(unknown);
  p.feed(good);
  auto fr = p.next();
  ASSERT_TRUE(fr);
  EXPECT_EQ(fr->msgid, MissionItemReached::kId);
  EXPECT_EQ(std::get<MissionItemReached>(*decode(*fr)).seq, 42);
  EXPECT_FALSE(p.next());
  EXPECT_EQ(p.stats().signed_dropped, 1u);
  EXPECT_EQ(p.stats().unknown_msgid, 1u);
}

TEST(Parser, BadCrcIsDroppedAndNextFrameFound) {
  auto bad = encode(Heartbeat{}, 1, 1, 0);
  bad[bad.size() - 1] ^= 0x55;
  const auto good = encode(SetMode{1, 1, 4}, 255, 190, 1);
  Parser p;
  p.feed(bad);
  p.feed(good);
  auto fr = p.next();
  ASSERT_TRUE(fr);
  EXPECT_EQ(fr->msgid, SetMode::kId);
  EXPECT_EQ(p.stats().bad_crc, 1u);
}

TEST(Parser, AStartClaimingMoreThanItsMessageCanHoldIsRefusedAtOnce) {
  // A junk start marker naming a known id with a 254-byte payload: no MISSION_ITEM_REACHED is
  // that long, so the parser must not wait for 254 bytes (swallowing the frame that follows)
  // nor accept them on a lucky checksum.
  const std::vector<uint8_t> junk = {
      kMagicV2, 254, 0, 0, 7, 1, 1, static_cast<uint8_t>(MissionItemReached::kId), 0, 0};
  const auto good = encode(MissionItemReached{42}, 1, 1, 8);
  Parser p;
  p.feed(junk);
  p.feed(good);
  auto fr = p.next();
  ASSERT_TRUE(fr);
  EXPECT_EQ(fr->msgid, MissionItemReached::kId);
  EXPECT_EQ(fr->seq, 8);
  EXPECT_EQ(p.stats().bad_length, 1u);
}

RC_GTEST_PROP(Codec, RoundTripsEveryMessage, (uint64_t seed)) {
  SplitMix64 rng(seed);
  const Message m = random_any_message(rng);
  const bool v1 = message_id(m) < 256 && rng.next() % 4 == 0;
  Parser p;
  p.feed(encode(m, 1, 2, 3, v1 ? Version::v1 : Version::v2));
  auto fr = p.next();
  RC_ASSERT(fr.has_value());
  auto back = decode(*fr);
  RC_ASSERT(back.has_value());
  if (!v1) RC_ASSERT(same_fields(*back, m));
  // MAVLink 1: same base fields, extensions zero.
  RC_ASSERT(encode_payload(*back).size() == encode_payload(m).size());
}

RC_GTEST_PROP(Parser, ResyncsOverGarbageAndAnyChunking, (uint64_t seed)) {
  SplitMix64 rng(seed);
  std::vector<Message> sent;
  std::vector<uint8_t> stream;
  for (int i = 0; i < 20; ++i) {
    const size_t junk = rng.next() % 40;
    for (size_t k = 0; k < junk; ++k) {
      // Start markers are over-represented so the parser really has to reject false starts.
      const uint64_t x = rng.next();
      stream.push_back(x % 5 == 0 ? (x % 2 ? kMagicV2 : kMagicV1) : static_cast<uint8_t>(x >> 8));
    }
    sent.push_back(random_any_message(rng));
    const auto f = encode(sent.back(), 1, 1, static_cast<uint8_t>(i));
    stream.insert(stream.end(), f.begin(), f.end());
  }
  // A false start in the last junk waits for its claimed length (at most 280 bytes): later
  // traffic resolves it, here some idle bytes.
  stream.insert(stream.end(), 300, 0);
  Parser p;
  std::vector<Frame> got;
  for (size_t at = 0; at < stream.size();) {
    const size_t n = std::min<size_t>(stream.size() - at, 1 + rng.next() % 64);
    p.feed(std::span(stream).subspan(at, n));
    at += n;
    while (auto f = p.next()) got.push_back(std::move(*f));
  }
  // Every sent frame comes out, in order, with a rare false frame from the junk in between.
  // Only a false frame that passed its checksum (MAVLink's 16-bit CRC: about 1 in 65 536 false
  // starts of a known id and a possible length) may swallow real frames after it, so a lost
  // frame must come with a false one delivered.
  size_t matched = 0, false_frames = 0, j = 0;
  for (const Frame& f : got) {
    auto m = decode(f);
    size_t k = j;
    while (k < sent.size() && !(m && f.seq == k && same_fields(*m, sent[k]))) ++k;
    if (k == sent.size()) {
      ++false_frames;
      continue;
    }
    ++matched;
    j = k + 1;
  }
  RC_ASSERT(matched == sent.size() || false_frames > 0);
}

TEST(Decode, RejectsOverlongPayload) {
  Frame f;
  f.msgid = MissionItemReached::kId;
  f.payload = {1, 2, 3};
  EXPECT_FALSE(decode(f));
  f.msgid = 999;
  EXPECT_FALSE(decode(f));
}

}  // namespace
}  // namespace staygo::mavlink
