// The Observer–robot link's datagram: a small versioned binary format with an HMAC. C++14.
//
// Layout (all integers little-endian, written byte by byte; doubles as their IEEE-754 bits):
//   0  u32 magic "COOP"        4  u8 version (2)        5  u8 payload type
//   6  u16 sender id           8  u32 session           12 u32 sequence number
//   16 i64 send time, µs on the sender's clock          24 u16 payload length
//   26 payload                 26+len  32-byte HMAC-SHA256 over bytes [0, 26+len)
// Payloads: observer points (capture age, frame seq, three points, robots) or a status flag.
// Version 2 (issue 17): the status payload is u8 flag, u8 push vote (PeerStatus::votes); version 1
// carried the flag alone. Versions are not mixed: a datagram of another version is rejected
// (kWrongVersion) after its HMAC checks out, so the reader can name the out-of-date sender.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "coop/platform/types.hpp"

namespace coop {
namespace net {

constexpr std::uint32_t kMagic = 0x504F4F43u;  // bytes 'C' 'O' 'O' 'P'
constexpr std::uint8_t kVersion = 2;
constexpr std::size_t kHeaderBytes = 26;
constexpr std::size_t kMacBytes = 32;
constexpr std::size_t kMaxRobotPoints = 32;
/// Largest datagram we send or accept: stays under one Ethernet/Wi-Fi MTU.
constexpr std::size_t kMaxDatagramBytes = 1200;

/// A pre-shared 256-bit HMAC key.
struct Key {
  std::array<std::uint8_t, 32> bytes{};
};

/// Reads a key file: 64 hexadecimal digits (surrounding whitespace allowed). Throws
/// std::runtime_error naming the file on any problem.
Key load_key_file(const std::string& path);
/// Parses 64 hexadecimal digits; throws std::runtime_error otherwise.
Key key_from_hex(const std::string& hex);
/// A fresh random key (libsodium's CSPRNG), e.g. for an in-process loopback link.
Key random_key();

enum class PayloadType : std::uint8_t { kObserverPoints = 1, kStatus = 2 };

/// Everything a datagram carries, decoded.
struct Message {
  std::uint8_t version = kVersion;
  PayloadType type = PayloadType::kStatus;
  std::uint16_t sender_id = 0;
  /// Chosen at random when the sender starts, so a restarted sender is told from a replay.
  std::uint32_t session = 0;
  std::uint32_t seq = 0;
  /// Send time on the sender's clock, microseconds (informational: clocks are not shared).
  std::int64_t send_time_us = 0;

  // kObserverPoints: points.stamp_s is not sent; capture_age_us is (send time − capture time).
  ObserverPoints points;
  std::uint32_t capture_age_us = 0;

  // kStatus
  Status status = Status::kInactive;
  std::uint8_t votes = 0;  ///< the sender's push vote (PeerStatus::votes)
};

/// Serialises and signs a message. Throws std::invalid_argument if it has more than
/// kMaxRobotPoints robots.
std::vector<std::uint8_t> encode(const Message& message, const Key& key);

enum class DecodeResult { kOk, kMalformed, kUnauthenticated, kWrongVersion };

/// Checks and parses one datagram: framing, then the HMAC, then the version, then the payload.
/// Never throws; `out` is written on kOk, and only its header fields (version, type, sender,
/// session, seq, send time) on kWrongVersion.
DecodeResult decode(const std::uint8_t* data, std::size_t size, const Key& key, Message* out);

/// The reader's message for an authentic datagram of another version (kWrongVersion).
std::string wrong_version_message(const Message& header);

}  // namespace net
}  // namespace coop
