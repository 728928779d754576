#include "coop/net/udp.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace coop {
namespace net {
namespace {

sockaddr_in to_sockaddr(const Endpoint& e) {
  sockaddr_in a;
  std::memset(&a, 0, sizeof a);
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(e.address);
  a.sin_port = htons(e.port);
  return a;
}

Endpoint from_sockaddr(const sockaddr_in& a) {
  Endpoint e;
  e.address = ntohl(a.sin_addr.s_addr);
  e.port = ntohs(a.sin_port);
  return e;
}

std::string errno_text() {
  return std::strerror(errno);
}

}  // namespace

std::string Endpoint::to_string() const {
  char buf[INET_ADDRSTRLEN] = {0};
  const in_addr a = {htonl(address)};
  inet_ntop(AF_INET, &a, buf, sizeof buf);
  return std::string(buf) + ":" + std::to_string(port);
}

Endpoint parse_endpoint(const std::string& text) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    throw NetError("'" + text + "' is not host:port");
  }
  const std::string host = text.substr(0, colon), port_text = text.substr(colon + 1);
  char* end = nullptr;
  const long port = std::strtol(port_text.c_str(), &end, 10);
  if (*end != '\0' || port < 0 || port > 65535) {
    throw NetError("'" + text + "': port must be 0–65535");
  }
  Endpoint e;
  e.port = static_cast<std::uint16_t>(port);
  in_addr a;
  if (inet_pton(AF_INET, host.c_str(), &a) == 1) {
    e.address = ntohl(a.s_addr);
    return e;
  }
  addrinfo hints;
  std::memset(&hints, 0, sizeof hints);
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const int rc = getaddrinfo(host.c_str(), nullptr, &hints, &found);
  if (rc != 0 || found == nullptr) {
    throw NetError("'" + text + "': cannot resolve host: " + gai_strerror(rc));
  }
  e.address = ntohl(reinterpret_cast<sockaddr_in*>(found->ai_addr)->sin_addr.s_addr);
  freeaddrinfo(found);
  return e;
}

Endpoint loopback(std::uint16_t port) {
  Endpoint e;
  e.address = INADDR_LOOPBACK;
  e.port = port;
  return e;
}

UdpSocket::UdpSocket(const Endpoint& bind) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd_ < 0) throw NetError("socket: " + errno_text());
  const int flags = ::fcntl(fd_, F_GETFL, 0);
  const int one = 1;
  ::setsockopt(fd_, SOL_SOCKET, SO_BROADCAST, &one, sizeof one);  // robots may use x.x.x.255
  const sockaddr_in a = to_sockaddr(bind);
  if (flags < 0 || ::fcntl(fd_, F_SETFL, flags | O_NONBLOCK) < 0 ||
      ::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) < 0) {
    const std::string why = errno_text();
    ::close(fd_);
    fd_ = -1;
    throw NetError("bind " + bind.to_string() + ": " + why);
  }
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

UdpSocket::UdpSocket(UdpSocket&& other) noexcept : fd_(other.fd_) {
  other.fd_ = -1;
}

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

bool UdpSocket::send_to(const Endpoint& to, const std::uint8_t* data, std::size_t size) {
  const sockaddr_in a = to_sockaddr(to);
  const ssize_t n =
      ::sendto(fd_, data, size, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&a), sizeof a);
  return n == static_cast<ssize_t>(size);
}

long UdpSocket::receive(std::uint8_t* buf, std::size_t capacity, Endpoint* from) {
  sockaddr_in a;
  socklen_t len = sizeof a;
  // MSG_TRUNC: report the real length so oversized datagrams are recognised and dropped.
  const ssize_t n = ::recvfrom(fd_, buf, capacity, MSG_DONTWAIT | MSG_TRUNC,
                               reinterpret_cast<sockaddr*>(&a), &len);
  if (n < 0) return -1;
  if (from) *from = from_sockaddr(a);
  return static_cast<long>(n);
}

Endpoint UdpSocket::local_endpoint() const {
  sockaddr_in a;
  socklen_t len = sizeof a;
  std::memset(&a, 0, sizeof a);
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) < 0) {
    throw NetError("getsockname: " + errno_text());
  }
  return from_sockaddr(a);
}

}  // namespace net
}  // namespace coop
