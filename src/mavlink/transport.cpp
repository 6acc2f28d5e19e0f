#include "mavlink/transport.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <utility>

#include "core/text.hpp"

namespace staygo::mavlink {

Expected<Endpoint> parse_endpoint(std::string_view url) {
  const auto bad = [&](std::string_view why) {
    return Error{ErrorCode::invalid_input,
                 fmt::format("{}: {} (expected tcp:HOST:PORT, udp:HOST:PORT or "
                             "serial:/dev/ttyX:BAUD)",
                             url, why)};
  };
  const size_t colon = url.find(':');
  const size_t last = url.rfind(':');
  if (colon == std::string_view::npos || last == colon) return bad("missing fields");
  const std::string_view scheme = url.substr(0, colon);
  const std::string_view middle = url.substr(colon + 1, last - colon - 1);
  const auto number = parse_int(url.substr(last + 1));
  Endpoint e;
  if (scheme == "tcp" || scheme == "udp") {
    e.kind = scheme == "tcp" ? Endpoint::Kind::tcp : Endpoint::Kind::udp;
    if (middle.empty()) return bad("empty host");
    if (!number || *number < 0 || *number > 65535) return bad("port must be 0..65535");
    e.host = std::string(middle);
    e.port = static_cast<uint16_t>(*number);
  } else if (scheme == "serial") {
    e.kind = Endpoint::Kind::serial;
    if (middle.empty()) return bad("empty device");
    if (!number || *number <= 0) return bad("baud must be a positive number");
    e.device = std::string(middle);
    e.baud = static_cast<int>(*number);
  } else {
    return bad("unknown scheme");
  }
  return e;
}

namespace {

Error sys_error(const std::string& what) {
  return Error{ErrorCode::io_error, fmt::format("{}: {}", what, std::strerror(errno))};
}

// Waits until fd is readable; false on timeout.
bool wait_readable(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  while (true) {
    const int r = ::poll(&p, 1, timeout_ms);
    if (r < 0 && errno == EINTR) continue;
    return r > 0;
  }
}

Status write_all(int fd, std::span<const uint8_t> bytes, const std::string& name) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::send(fd, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) {
        pollfd p{fd, POLLOUT, 0};
        ::poll(&p, 1, 100);
        continue;
      }
      return sys_error(name + ": send");
    }
    done += static_cast<size_t>(n);
  }
  return Ok{};
}

Expected<sockaddr_in> resolve(const Endpoint& e) {
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = e.kind == Endpoint::Kind::tcp ? SOCK_STREAM : SOCK_DGRAM;
  addrinfo* res = nullptr;
  const int rc = ::getaddrinfo(e.host.c_str(), nullptr, &hints, &res);
  if (rc != 0 || !res)
    return Error{ErrorCode::not_found,
                 fmt::format("{}: cannot resolve: {}", e.host, ::gai_strerror(rc))};
  sockaddr_in addr{};
  std::memcpy(&addr, res->ai_addr, sizeof addr);
  ::freeaddrinfo(res);
  addr.sin_port = htons(e.port);
  return addr;
}

uint16_t bound_port(int fd) {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  if (::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) return 0;
  return ntohs(a.sin_port);
}

class Fd {
 public:
  explicit Fd(int fd = -1) : fd_(fd) {}
  Fd(Fd&& o) noexcept : fd_(std::exchange(o.fd_, -1)) {}
  Fd& operator=(Fd&& o) noexcept {
    reset(std::exchange(o.fd_, -1));
    return *this;
  }
  ~Fd() { reset(); }
  void reset(int fd = -1) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = fd;
  }
  int get() const { return fd_; }

 private:
  int fd_;
};

class TcpClient final : public Link {
 public:
  TcpClient(Fd fd, std::string name) : fd_(std::move(fd)), name_(std::move(name)) {}
  TcpClient(const TcpClient&) = delete;
  TcpClient& operator=(const TcpClient&) = delete;
  // A graceful close: our FIN after the last bytes, then what the peer still sends is read
  // (for at most kCloseDrainMs) until it closes too. Closing with unread telemetry in the
  // receive buffer would send a reset instead, and the peer could lose our last messages.
  ~TcpClient() override {
    if (fd_.get() < 0 || ::shutdown(fd_.get(), SHUT_WR) != 0) return;
    uint8_t buf[4096];
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(kCloseDrainMs);
    while (std::chrono::steady_clock::now() < until && wait_readable(fd_.get(), 20))
      if (::recv(fd_.get(), buf, sizeof buf, 0) <= 0) break;
  }
  static constexpr int kCloseDrainMs = 200;
  Status write(std::span<const uint8_t> b) override { return write_all(fd_.get(), b, name_); }
  Expected<size_t> read(std::span<uint8_t> buf, int timeout_ms) override {
    if (!wait_readable(fd_.get(), timeout_ms)) return size_t{0};
    const ssize_t n = ::recv(fd_.get(), buf.data(), buf.size(), 0);
    if (n == 0) return Error{ErrorCode::link_lost, name_ + ": connection closed by peer"};
    if (n < 0)
      return errno == EINTR || errno == EAGAIN ? Expected<size_t>(size_t{0})
                                               : Expected<size_t>(sys_error(name_));
    return static_cast<size_t>(n);
  }
  bool has_peer() const override { return true; }
  std::string describe() const override { return name_; }

 private:
  Fd fd_;
  std::string name_;
};

class TcpServer final : public Link {
 public:
  TcpServer(Fd listener, std::string name)
      : listener_(std::move(listener)), name_(std::move(name)) {}
  Status write(std::span<const uint8_t> b) override {
    accept_pending(0);
    if (client_.get() < 0) return Ok{};
    Status s = write_all(client_.get(), b, name_);
    if (!s) client_.reset();  // the client left: wait for the next one
    return Ok{};
  }
  Expected<size_t> read(std::span<uint8_t> buf, int timeout_ms) override {
    if (client_.get() < 0) {
      accept_pending(timeout_ms);
      if (client_.get() < 0) return size_t{0};
      timeout_ms = 0;
    }
    if (!wait_readable(client_.get(), timeout_ms)) return size_t{0};
    const ssize_t n = ::recv(client_.get(), buf.data(), buf.size(), 0);
    if (n <= 0) {
      if (n < 0 && (errno == EINTR || errno == EAGAIN)) return size_t{0};
      client_.reset();
      return size_t{0};
    }
    return static_cast<size_t>(n);
  }
  bool has_peer() const override { return client_.get() >= 0; }
  uint16_t local_port() const override { return bound_port(listener_.get()); }
  std::string describe() const override { return name_; }

 private:
  void accept_pending(int timeout_ms) {
    if (client_.get() >= 0 || !wait_readable(listener_.get(), timeout_ms)) return;
    const int fd = ::accept(listener_.get(), nullptr, nullptr);
    if (fd < 0) return;
    const int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    client_.reset(fd);
  }
  Fd listener_;
  Fd client_;
  std::string name_;
};

class UdpLink final : public Link {
 public:
  UdpLink(Fd fd, std::string name, std::optional<sockaddr_in> peer)
      : fd_(std::move(fd)), name_(std::move(name)), peer_(peer) {}
  Status write(std::span<const uint8_t> b) override {
    if (!peer_) return Ok{};
    const ssize_t n = ::sendto(fd_.get(), b.data(), b.size(), 0,
                               reinterpret_cast<const sockaddr*>(&*peer_), sizeof *peer_);
    if (n < 0 && errno != ECONNREFUSED) return sys_error(name_ + ": sendto");
    return Ok{};
  }
  Expected<size_t> read(std::span<uint8_t> buf, int timeout_ms) override {
    if (!wait_readable(fd_.get(), timeout_ms)) return size_t{0};
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n =
        ::recvfrom(fd_.get(), buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (n < 0) return size_t{0};  // e.g. ICMP port unreachable from an earlier send
    if (listening_reply_to_sender_) peer_ = from;
    return static_cast<size_t>(n);
  }
  bool has_peer() const override { return peer_.has_value(); }
  uint16_t local_port() const override { return bound_port(fd_.get()); }
  std::string describe() const override { return name_; }
  bool listening_reply_to_sender_ = false;

 private:
  Fd fd_;
  std::string name_;
  std::optional<sockaddr_in> peer_;
};

class SerialLink final : public Link {
 public:
  SerialLink(Fd fd, std::string name) : fd_(std::move(fd)), name_(std::move(name)) {}
  Status write(std::span<const uint8_t> b) override {
    size_t done = 0;
    while (done < b.size()) {
      const ssize_t n = ::write(fd_.get(), b.data() + done, b.size() - done);
      if (n < 0) {
        if (errno == EINTR || errno == EAGAIN) continue;
        return sys_error(name_ + ": write");
      }
      done += static_cast<size_t>(n);
    }
    return Ok{};
  }
  Expected<size_t> read(std::span<uint8_t> buf, int timeout_ms) override {
    if (!wait_readable(fd_.get(), timeout_ms)) return size_t{0};
    const ssize_t n = ::read(fd_.get(), buf.data(), buf.size());
    if (n < 0)
      return errno == EINTR || errno == EAGAIN ? Expected<size_t>(size_t{0})
                                               : Expected<size_t>(sys_error(name_));
    return static_cast<size_t>(n);
  }
  bool has_peer() const override { return true; }
  std::string describe() const override { return name_; }

 private:
  Fd fd_;
  std::string name_;
};

Expected<speed_t> baud_constant(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 500000:
      return B500000;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    case 1500000:
      return B1500000;
    case 2000000:
      return B2000000;
    default:
      return Error{ErrorCode::invalid_input, fmt::format("serial: unsupported baud rate {}", baud)};
  }
}

}  // namespace

Expected<std::unique_ptr<Link>> open_link(const Endpoint& e, LinkMode mode) {
  if (e.kind == Endpoint::Kind::serial) {
    auto speed = baud_constant(e.baud);
    if (!speed) return speed.error();
    Fd fd(::open(e.device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC));
    if (fd.get() < 0) return sys_error(e.device);
    termios tio{};
    if (::tcgetattr(fd.get(), &tio) != 0) return sys_error(e.device + ": tcgetattr");
    ::cfmakeraw(&tio);
    tio.c_cflag |= CLOCAL | CREAD;
    tio.c_cflag &= ~(CSTOPB | CRTSCTS);
    ::cfsetispeed(&tio, *speed);
    ::cfsetospeed(&tio, *speed);
    if (::tcsetattr(fd.get(), TCSANOW, &tio) != 0) return sys_error(e.device + ": tcsetattr");
    return std::unique_ptr<Link>(
        std::make_unique<SerialLink>(std::move(fd), fmt::format("serial:{}:{}", e.device, e.baud)));
  }
  auto addr = resolve(e);
  if (!addr) return addr.error();
  const bool tcp = e.kind == Endpoint::Kind::tcp;
  Fd fd(::socket(AF_INET, (tcp ? SOCK_STREAM : SOCK_DGRAM) | SOCK_CLOEXEC, 0));
  if (fd.get() < 0) return sys_error("socket");
  const std::string name = fmt::format("{}:{}:{}", tcp ? "tcp" : "udp", e.host, e.port);
  if (mode == LinkMode::listen) {
    const int one = 1;
    ::setsockopt(fd.get(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    if (::bind(fd.get(), reinterpret_cast<const sockaddr*>(&*addr), sizeof *addr) != 0)
      return sys_error(name + ": bind");
    const std::string bound =
        fmt::format("{}:{}:{}", tcp ? "tcp" : "udp", e.host, bound_port(fd.get()));
    if (tcp) {
      if (::listen(fd.get(), 4) != 0) return sys_error(name + ": listen");
      return std::unique_ptr<Link>(std::make_unique<TcpServer>(std::move(fd), bound));
    }
    auto link = std::make_unique<UdpLink>(std::move(fd), bound, std::nullopt);
    link->listening_reply_to_sender_ = true;
    return std::unique_ptr<Link>(std::move(link));
  }
  if (tcp) {
    if (::connect(fd.get(), reinterpret_cast<const sockaddr*>(&*addr), sizeof *addr) != 0)
      return sys_error(name + ": connect");
    const int one = 1;
    ::setsockopt(fd.get(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    return std::unique_ptr<Link>(std::make_unique<TcpClient>(std::move(fd), name));
  }
  return std::unique_ptr<Link>(std::make_unique<UdpLink>(std::move(fd), name, *addr));
}

Expected<std::unique_ptr<Link>> open_link(std::string_view url, LinkMode mode) {
  auto e = parse_endpoint(url);
  if (!e) return e.error();
  return open_link(*e, mode);
}

Connection::Connection(std::unique_ptr<Link> link, uint8_t sysid, uint8_t compid)
    : link_(std::move(link)), sysid_(sysid), compid_(compid) {}

Status Connection::send(const Message& msg) {
  const auto bytes = encode(msg, sysid_, compid_, seq_++);
  return link_->write(bytes);
}

Expected<std::optional<Frame>> Connection::receive(int timeout_ms) {
  if (auto f = parser_.next()) return std::optional<Frame>(std::move(f));
  uint8_t buf[2048];
  // One wait for bytes, then drain what is already there without waiting; a bounded number
  // of reads, so a peer streaming bytes that never form a frame cannot hold the caller here.
  int reads = 0;
  for (int wait = timeout_ms; reads < kMaxReadsPerReceive; wait = 0, ++reads) {
    auto n = link_->read(buf, wait);
    if (!n) return n.error();
    if (*n == 0) return std::optional<Frame>();
    parser_.feed(std::span<const uint8_t>(buf, *n));
    if (auto f = parser_.next()) return std::optional<Frame>(std::move(f));
  }
  return std::optional<Frame>();
}

}  // namespace staygo::mavlink
