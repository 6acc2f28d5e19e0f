#include "mavlink/codec.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <type_traits>

namespace staygo::mavlink {

uint16_t crc_accumulate(uint8_t byte, uint16_t crc) {
  // The byte-wise form of CRC-16/MCRF4XX used by MAVLink's checksum.h.
  uint8_t tmp = byte ^ static_cast<uint8_t>(crc & 0xFF);
  tmp ^= static_cast<uint8_t>(tmp << 4);
  return static_cast<uint16_t>((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4));
}

uint16_t crc_x25(std::span<const uint8_t> data, uint16_t crc) {
  for (uint8_t b : data) crc = crc_accumulate(b, crc);
  return crc;
}

namespace {

uint16_t crc_string(const char* s, uint16_t crc) {
  for (; *s; ++s) crc = crc_accumulate(static_cast<uint8_t>(*s), crc);
  return crc;
}

// Size of one element of an XML field type.
size_t type_size(std::string_view type) {
  if (type == "char" || type == "int8_t" || type == "uint8_t" || type == "uint8_t_mavlink_version")
    return 1;
  if (type == "int16_t" || type == "uint16_t") return 2;
  if (type == "int32_t" || type == "uint32_t" || type == "float") return 4;
  if (type == "int64_t" || type == "uint64_t" || type == "double") return 8;
  throw std::logic_error(fmt::format("mavlink: unknown field type {}", type));
}

// Declaration indices in wire order.
std::vector<size_t> wire_order(std::span<const FieldDef> fields) {
  std::vector<size_t> base, ext;
  for (size_t i = 0; i < fields.size(); ++i) (fields[i].extension ? ext : base).push_back(i);
  std::stable_sort(base.begin(), base.end(), [&](size_t a, size_t b) {
    return type_size(fields[a].type) > type_size(fields[b].type);
  });
  base.insert(base.end(), ext.begin(), ext.end());
  return base;
}

size_t field_bytes(const FieldDef& f) {
  return type_size(f.type) * static_cast<size_t>(f.array_len ? f.array_len : 1);
}

struct Layout {
  MessageInfo info;
  std::vector<size_t> offset;  // by declaration index
};

Layout make_layout(uint32_t id, const char* name, std::span<const FieldDef> fields) {
  Layout l;
  l.info.id = id;
  l.info.name = name;
  l.info.crc_extra = compute_crc_extra(name, fields);
  l.offset.assign(fields.size(), 0);
  size_t off = 0, min_len = 0;
  for (size_t i : wire_order(fields)) {
    l.offset[i] = off;
    off += field_bytes(fields[i]);
    if (!fields[i].extension) min_len = off;
  }
  l.info.min_len = static_cast<uint8_t>(min_len);
  l.info.max_len = static_cast<uint8_t>(off);
  return l;
}

template <typename M>
const Layout& layout_of() {
  static const Layout l = make_layout(M::kId, M::kName, M::kFields);
  return l;
}

// Little-endian scalar access without relying on the host's byte order.
template <typename T>
void put_scalar(uint8_t* p, T v) {
  using U = std::make_unsigned_t<std::conditional_t<
      std::is_same_v<T, float>, int32_t,
      std::conditional_t<std::is_same_v<T, double>, int64_t,
                         std::conditional_t<std::is_same_v<T, char>, int8_t, T>>>>;
  U u = std::bit_cast<U>(v);
  for (size_t i = 0; i < sizeof(U); ++i) p[i] = static_cast<uint8_t>(u >> (8 * i));
}
template <typename T>
T get_scalar(const uint8_t* p) {
  using U = std::make_unsigned_t<std::conditional_t<
      std::is_same_v<T, float>, int32_t,
      std::conditional_t<std::is_same_v<T, double>, int64_t,
                         std::conditional_t<std::is_same_v<T, char>, int8_t, T>>>>;
  U u = 0;
  for (size_t i = 0; i < sizeof(U); ++i) u = static_cast<U>(u | (static_cast<U>(p[i]) << (8 * i)));
  return std::bit_cast<T>(u);
}

template <typename T>
struct is_std_array : std::false_type {};
template <typename T, size_t N>
struct is_std_array<std::array<T, N>> : std::true_type {};

template <typename T>
void put_field(uint8_t* p, const T& v) {
  if constexpr (is_std_array<T>::value) {
    for (size_t i = 0; i < v.size(); ++i) put_scalar(p + i * sizeof(v[0]), v[i]);
  } else {
    put_scalar(p, v);
  }
}
template <typename T>
void get_field(const uint8_t* p, T& v) {
  if constexpr (is_std_array<T>::value) {
    for (size_t i = 0; i < v.size(); ++i)
      v[i] = get_scalar<typename T::value_type>(p + i * sizeof(v[0]));
  } else {
    v = get_scalar<T>(p);
  }
}

template <typename M>
std::vector<uint8_t> payload_of(const M& m) {
  const Layout& l = layout_of<M>();
  std::vector<uint8_t> out(l.info.max_len, 0);
  size_t i = 0;
  std::apply([&](const auto&... f) { ((put_field(out.data() + l.offset[i++], f)), ...); },
             const_cast<M&>(m).members());
  return out;
}

template <typename M>
M message_from(std::span<const uint8_t> payload) {
  const Layout& l = layout_of<M>();
  std::vector<uint8_t> full(l.info.max_len, 0);  // zero extension of a truncated payload
  std::copy_n(payload.begin(), std::min(payload.size(), full.size()), full.begin());
  M m;
  size_t i = 0;
  std::apply([&](auto&... f) { ((get_field(full.data() + l.offset[i++], f)), ...); }, m.members());
  return m;
}

template <size_t... I>
std::vector<MessageInfo> make_all_info(std::index_sequence<I...>) {
  return {layout_of<std::variant_alternative_t<I, Message>>().info...};
}

using Decoder = Message (*)(std::span<const uint8_t>);
template <size_t... I>
std::vector<std::pair<uint32_t, Decoder>> make_decoders(std::index_sequence<I...>) {
  return {{std::variant_alternative_t<I, Message>::kId, [](std::span<const uint8_t> p) -> Message {
             return message_from<std::variant_alternative_t<I, Message>>(p);
           }}...};
}

constexpr auto kIndices = std::make_index_sequence<std::variant_size_v<Message>>{};

}  // namespace

uint8_t compute_crc_extra(const char* name, std::span<const FieldDef> fields) {
  // mavgen: crc over "NAME " then, for each base field in wire order, "type name " and, for an
  // array, its length as one byte; folded to 8 bits.
  uint16_t crc = crc_string(name, 0xFFFF);
  crc = crc_accumulate(' ', crc);
  for (size_t i : wire_order(fields)) {
    const FieldDef& f = fields[i];
    if (f.extension) continue;
    std::string_view type = f.type;
    if (type == "uint8_t_mavlink_version") type = "uint8_t";
    for (char c : type) crc = crc_accumulate(static_cast<uint8_t>(c), crc);
    crc = crc_accumulate(' ', crc);
    crc = crc_string(f.name, crc);
    crc = crc_accumulate(' ', crc);
    if (f.array_len) crc = crc_accumulate(static_cast<uint8_t>(f.array_len), crc);
  }
  return static_cast<uint8_t>((crc & 0xFF) ^ (crc >> 8));
}

const std::vector<MessageInfo>& all_message_info() {
  static const std::vector<MessageInfo> infos = make_all_info(kIndices);
  return infos;
}

const MessageInfo* find_message_info(uint32_t msgid) {
  for (const MessageInfo& i : all_message_info())
    if (i.id == msgid) return &i;
  return nullptr;
}

std::vector<uint8_t> encode_payload(const Message& msg) {
  return std::visit([](const auto& m) { return payload_of(m); }, msg);
}

std::vector<uint8_t> encode(const Message& msg, uint8_t sysid, uint8_t compid, uint8_t seq,
                            Version version) {
  const uint32_t id = message_id(msg);
  const MessageInfo& info = *find_message_info(id);
  std::vector<uint8_t> payload = encode_payload(msg);
  std::vector<uint8_t> out;
  if (version == Version::v1) {
    if (id > 255) throw std::invalid_argument(fmt::format("mavlink: id {} has no v1 form", id));
    payload.resize(info.min_len);
    out = {kMagicV1, static_cast<uint8_t>(payload.size()),
           seq,      sysid,
           compid,   static_cast<uint8_t>(id)};
  } else {
    // Trailing zeros are not sent; the receiver restores them. One byte always stays.
    while (payload.size() > 1 && payload.back() == 0) payload.pop_back();
    out = {kMagicV2,
           static_cast<uint8_t>(payload.size()),
           0,
           0,
           seq,
           sysid,
           compid,
           static_cast<uint8_t>(id & 0xFF),
           static_cast<uint8_t>((id >> 8) & 0xFF),
           static_cast<uint8_t>((id >> 16) & 0xFF)};
  }
  out.insert(out.end(), payload.begin(), payload.end());
  uint16_t crc = crc_x25(std::span(out).subspan(1));
  crc = crc_accumulate(info.crc_extra, crc);
  out.push_back(static_cast<uint8_t>(crc & 0xFF));
  out.push_back(static_cast<uint8_t>(crc >> 8));
  return out;
}

Expected<Message> decode(const Frame& frame) {
  static const auto decoders = make_decoders(kIndices);
  for (const auto& [id, fn] : decoders) {
    if (id != frame.msgid) continue;
    const MessageInfo& info = *find_message_info(id);
    if (frame.payload.size() > info.max_len)
      return Error{ErrorCode::link_malformed,
                   fmt::format("mavlink: {} payload of {} bytes, at most {} expected", info.name,
                               frame.payload.size(), info.max_len)};
    return fn(frame.payload);
  }
  return Error{ErrorCode::link_malformed,
               fmt::format("mavlink: unknown message id {}", frame.msgid)};
}

void Parser::feed(std::span<const uint8_t> bytes) {
  if (pos_ > 4096 && pos_ * 2 > buf_.size()) {  // compact now and then, not per byte
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(pos_));
    pos_ = 0;
  }
  buf_.insert(buf_.end(), bytes.begin(), bytes.end());
}

std::optional<Frame> Parser::next() {
  while (true) {
    // Hunt for a start marker.
    size_t start = pos_;
    while (start < buf_.size() && buf_[start] != kMagicV1 && buf_[start] != kMagicV2) ++start;
    stats_.bytes_skipped += start - pos_;
    pos_ = start;
    if (pos_ >= buf_.size()) return std::nullopt;

    const uint8_t* p = buf_.data() + pos_;
    const size_t avail = buf_.size() - pos_;
    const bool v2 = p[0] == kMagicV2;
    const size_t header_len = v2 ? 10 : 6;
    if (avail < 2) return std::nullopt;
    const size_t payload_len = p[1];
    if (v2 && avail < 3) return std::nullopt;
    const uint8_t incompat = v2 ? p[2] : 0;
    const size_t total =
        header_len + payload_len + 2 + ((incompat & kIncompatSigned) ? kSignatureLen : 0);
    if (avail < header_len) return std::nullopt;

    auto reject = [&](uint64_t& counter) {
      ++counter;
      ++pos_;  // scan on from the byte after this start marker
      ++stats_.bytes_skipped;
    };
    if (incompat & ~kIncompatSigned) {
      reject(stats_.bad_flags);
      continue;
    }
    const uint32_t msgid =
        v2 ? (uint32_t{p[7]} | (uint32_t{p[8]} << 8) | (uint32_t{p[9]} << 16)) : p[5];
    const MessageInfo* info = find_message_info(msgid);
    if (!info) {
      // Unknown id: decided without waiting for the rest, so junk cannot stall the stream.
      reject(stats_.unknown_msgid);
      continue;
    }
    if (payload_len > info->max_len) {
      // MAVLink 2 only truncates a payload, never pads it: no real frame of this id is longer.
      reject(stats_.bad_length);
      continue;
    }
    if (avail < total) return std::nullopt;
    uint16_t crc = crc_x25(std::span(p + 1, header_len - 1 + payload_len));
    crc = crc_accumulate(info->crc_extra, crc);
    const uint16_t got =
        static_cast<uint16_t>(p[header_len + payload_len] | (p[header_len + payload_len + 1] << 8));
    if (crc != got) {
      reject(stats_.bad_crc);
      continue;
    }
    if (incompat & kIncompatSigned) {
      ++stats_.signed_dropped;
      pos_ += total;
      continue;
    }
    Frame f;
    f.version = v2 ? 2 : 1;
    f.incompat_flags = incompat;
    f.compat_flags = v2 ? p[3] : 0;
    f.seq = v2 ? p[4] : p[2];
    f.sysid = v2 ? p[5] : p[3];
    f.compid = v2 ? p[6] : p[4];
    f.msgid = msgid;
    f.payload.assign(p + header_len, p + header_len + payload_len);
    pos_ += total;
    if (pos_ == buf_.size()) {
      buf_.clear();
      pos_ = 0;
    }
    ++stats_.frames;
    return f;
  }
}

}  // namespace staygo::mavlink
