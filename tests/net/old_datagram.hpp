// A status datagram as a version-1 peer (before the push vote, issue 17) sends it: the flag
// alone, signed with the same key. For the tests that an old peer is rejected by name.
#pragma once

#include <sodium.h>

#include <cstdint>
#include <vector>

#include "coop/net/datagram.hpp"

namespace coop {
namespace net {

inline std::vector<std::uint8_t> version_1_status(const Message& status, const Key& key) {
  std::vector<std::uint8_t> bytes = encode(status, key);
  bytes.resize(kHeaderBytes + 1);  // the header and the flag; the vote byte and MAC go
  bytes[4] = 1;
  bytes[24] = 1;  // payload length, little-endian
  bytes[25] = 0;
  std::uint8_t mac[kMacBytes];
  crypto_auth_hmacsha256(mac, bytes.data(), bytes.size(), key.bytes.data());
  bytes.insert(bytes.end(), mac, mac + kMacBytes);
  return bytes;
}

}  // namespace net
}  // namespace coop
