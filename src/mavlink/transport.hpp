#pragma once
// Byte links for MAVLink over POSIX sockets and serial ports (no external library).
//
//   tcp:HOST:PORT           connect: TCP client; listen: TCP server, one client at a time
//                           (a new client may connect after the previous one left)
//   udp:HOST:PORT           connect: send to HOST:PORT, read its replies;
//                           listen: bind HOST:PORT, reply to whoever sent the last datagram
//   serial:/dev/ttyX:BAUD   raw 8N1 termios; mode is ignored
//
// PORT 0 when listening picks an ephemeral port (see Link::local_port()).
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "core/expected.hpp"
#include "mavlink/codec.hpp"

namespace staygo::mavlink {

struct Endpoint {
  enum class Kind { tcp, udp, serial };
  Kind kind = Kind::tcp;
  std::string host;    // tcp/udp
  uint16_t port = 0;   // tcp/udp
  std::string device;  // serial
  int baud = 0;        // serial
};
// Errors name the URL and what is wrong with it.
Expected<Endpoint> parse_endpoint(std::string_view url);

enum class LinkMode { connect, listen };

class Link {
 public:
  virtual ~Link() = default;
  // Sends all bytes. A listening link with no peer yet drops them (and succeeds).
  virtual Status write(std::span<const uint8_t> bytes) = 0;
  // Waits up to timeout_ms (0: poll) for data; returns the number of bytes read, 0 on timeout.
  // A client link whose peer closed returns an error; a server link goes back to accepting.
  virtual Expected<size_t> read(std::span<uint8_t> buffer, int timeout_ms) = 0;
  virtual bool has_peer() const = 0;
  virtual uint16_t local_port() const { return 0; }
  virtual std::string describe() const = 0;
};

Expected<std::unique_ptr<Link>> open_link(const Endpoint& endpoint, LinkMode mode);
Expected<std::unique_ptr<Link>> open_link(std::string_view url, LinkMode mode);

// A link with a parser and a sequence counter: what a GCS, the mission executor or the
// vehicle emulator talks through.
class Connection {
 public:
  Connection(std::unique_ptr<Link> link, uint8_t sysid, uint8_t compid);
  Status send(const Message& msg);
  // The next verified frame, waiting at most timeout_ms for bytes; nullopt on timeout, and
  // after kMaxReadsPerReceive reads without a whole frame (bytes that never parse).
  Expected<std::optional<Frame>> receive(int timeout_ms);
  static constexpr int kMaxReadsPerReceive = 64;
  Link& link() { return *link_; }
  const ParserStats& parser_stats() const { return parser_.stats(); }
  uint8_t sysid() const { return sysid_; }
  uint8_t compid() const { return compid_; }
  // A component on board takes its vehicle's system id once it has seen the vehicle.
  void set_sysid(uint8_t sysid) { sysid_ = sysid; }

 private:
  std::unique_ptr<Link> link_;
  Parser parser_;
  uint8_t sysid_, compid_;
  uint8_t seq_ = 0;
};

}  // namespace staygo::mavlink
