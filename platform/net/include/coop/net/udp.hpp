// A non-blocking IPv4 UDP socket: never blocks, polled from the control tick. C++14.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace coop {
namespace net {

/// Socket, address or name-resolution failure.
class NetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An IPv4 address and UDP port.
struct Endpoint {
  std::uint32_t address = 0;  ///< host byte order; 0 = any
  std::uint16_t port = 0;     ///< 0 = any (bind to an ephemeral port)
  std::string to_string() const;
};

inline bool operator==(const Endpoint& a, const Endpoint& b) {
  return a.address == b.address && a.port == b.port;
}

/// Parses "host:port" (a dotted quad or a name, resolved once, IPv4). Throws NetError.
Endpoint parse_endpoint(const std::string& text);
/// 127.0.0.1 with the given port.
Endpoint loopback(std::uint16_t port = 0);

class UdpSocket {
 public:
  /// Opens a non-blocking socket bound to `bind` (port 0: an ephemeral port). Throws NetError.
  explicit UdpSocket(const Endpoint& bind);
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;

  /// Sends one datagram; false if the kernel refused it now (full buffer, unreachable).
  bool send_to(const Endpoint& to, const std::uint8_t* data, std::size_t size);
  /// Receives one pending datagram into `buf`; returns its size, or -1 when none is waiting.
  /// A datagram longer than `capacity` is reported with its full length (> capacity) and cut.
  long receive(std::uint8_t* buf, std::size_t capacity, Endpoint* from = nullptr);
  /// The bound address (with the ephemeral port filled in).
  Endpoint local_endpoint() const;

 private:
  int fd_ = -1;
};

}  // namespace net
}  // namespace coop
