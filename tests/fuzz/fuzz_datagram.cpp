// libFuzzer target for the Observer–robot datagram parser (platform/net). The first byte picks
// a mode: even → the rest is a datagram as received from the network; odd → the rest is a
// header + payload that the harness signs with the key first, so the fuzzer reaches the
// payload parser behind the HMAC. Anything decoded must re-encode to the same bytes.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "coop/net/datagram.hpp"

#include <sodium.h>

namespace {

coop::net::Key fuzz_key() {
  coop::net::Key k;
  for (std::size_t i = 0; i < k.bytes.size(); ++i) k.bytes[i] = static_cast<std::uint8_t>(i * 7);
  return k;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const coop::net::Key key = fuzz_key();
  std::vector<std::uint8_t> bytes(data + 1, data + size);
  if (data[0] & 1) {
    std::uint8_t mac[coop::net::kMacBytes];
    crypto_auth_hmacsha256(mac, bytes.data(), bytes.size(), key.bytes.data());
    bytes.insert(bytes.end(), mac, mac + sizeof mac);
  }
  coop::net::Message m;
  const coop::net::DecodeResult r = coop::net::decode(bytes.data(), bytes.size(), key, &m);
  if (r == coop::net::DecodeResult::kOk) {
    // The format has one encoding per message: decode ∘ encode is the identity.
    if (coop::net::encode(m, key) != bytes) std::abort();
  }
  return 0;
}
