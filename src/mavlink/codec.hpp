#pragma once
// MAVLink 2 framing (and reading MAVLink 1 frames) for the messages of mavlink/messages.hpp.
//
//   auto bytes = encode(Heartbeat{...}, /*sysid*/ 1, /*compid*/ 1, /*seq*/ 0);
//   Parser p;  p.feed(chunk);  while (auto f = p.next()) if (auto m = decode(*f)) ...
//
// Wire order: non-extension fields stably sorted by element size (largest first), then the
// extension fields in declaration order. Sending truncates trailing zero bytes of a MAVLink 2
// payload (at least one byte stays); receiving zero-extends a short payload. No signing.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/expected.hpp"
#include "mavlink/messages.hpp"

namespace staygo::mavlink {

inline constexpr uint8_t kMagicV1 = 0xFE;
inline constexpr uint8_t kMagicV2 = 0xFD;
inline constexpr uint8_t kIncompatSigned = 0x01;
inline constexpr size_t kSignatureLen = 13;

// CRC-16/MCRF4XX (X.25 polynomial 0x1021 reflected, init 0xFFFF), as MAVLink uses it.
uint16_t crc_accumulate(uint8_t byte, uint16_t crc);
uint16_t crc_x25(std::span<const uint8_t> data, uint16_t crc = 0xFFFF);

// What the codec knows about a message id, computed from its field list.
struct MessageInfo {
  uint32_t id = 0;
  const char* name = "";
  uint8_t crc_extra = 0;
  uint8_t min_len = 0;  // base (non-extension) payload length: the MAVLink 1 length
  uint8_t max_len = 0;  // with extensions
};
// nullptr for ids this codec does not know.
const MessageInfo* find_message_info(uint32_t msgid);
const std::vector<MessageInfo>& all_message_info();

// Computes CRC_EXTRA from a field list exactly as MAVLink's generator does (exposed for tests).
uint8_t compute_crc_extra(const char* name, std::span<const FieldDef> fields);

// One received frame with its payload as it came (before zero extension).
struct Frame {
  int version = 2;  // 1 or 2
  uint8_t incompat_flags = 0;
  uint8_t compat_flags = 0;
  uint8_t seq = 0;
  uint8_t sysid = 0;
  uint8_t compid = 0;
  uint32_t msgid = 0;
  std::vector<uint8_t> payload;
};

enum class Version { v1, v2 };

// Encodes one message into a complete frame. MAVLink 1 carries only the base fields and ids
// below 256 (throws std::invalid_argument otherwise).
std::vector<uint8_t> encode(const Message& msg, uint8_t sysid, uint8_t compid, uint8_t seq,
                            Version version = Version::v2);
// Payload only (full length, extensions included, no truncation).
std::vector<uint8_t> encode_payload(const Message& msg);

// Decodes a frame's payload into its typed message; an error names the message id or length.
Expected<Message> decode(const Frame& frame);

struct ParserStats {
  uint64_t frames = 0;          // delivered
  uint64_t bad_crc = 0;         // known id, checksum mismatch
  uint64_t unknown_msgid = 0;   // cannot be CRC-checked: dropped
  uint64_t bad_flags = 0;       // unknown incompatibility flags: dropped
  uint64_t bad_length = 0;      // known id, payload longer than the message can be: dropped
  uint64_t signed_dropped = 0;  // valid CRC but signed: skipped whole (signing unsupported)
  uint64_t bytes_skipped = 0;   // bytes discarded while hunting for a start marker
};

// Incremental parser: feed arbitrary chunks, take complete verified frames. After garbage, a
// bad checksum, unknown flags or an unknown message id it drops the start byte and scans on
// from the next byte, so a real frame right after (or inside) junk is still found. Frames with
// an unknown message id are dropped, because their checksum cannot be verified, and so are
// frames whose length exceeds their message's largest payload: such a start is junk, and
// refusing it at the header keeps a false start from swallowing the real frames after it.
class Parser {
 public:
  void feed(std::span<const uint8_t> bytes);
  std::optional<Frame> next();
  const ParserStats& stats() const { return stats_; }
  size_t buffered() const { return buf_.size() - pos_; }

 private:
  std::vector<uint8_t> buf_;
  size_t pos_ = 0;
  ParserStats stats_;
};

}  // namespace staygo::mavlink
