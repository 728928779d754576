// The datagram format: round trips, exact byte layout, and every way a datagram can be bad.
#include "coop/net/datagram.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "old_datagram.hpp"

namespace coop {
namespace net {
namespace {

Key test_key(std::uint8_t fill) {
  Key k;
  k.bytes.fill(fill);
  return k;
}

Message observer_message() {
  Message m;
  m.type = PayloadType::kObserverPoints;
  m.sender_id = 0x1234;
  m.session = 0xCAFEBABE;
  m.seq = 0x01020304;
  m.send_time_us = -5;  // negative on purpose: sign survives the unsigned encoding
  m.capture_age_us = 33000;
  m.points.seq = 77;
  m.points.marker_a = {100.25, 200.5, true};
  m.points.marker_b = {1919.75, 0.125, true};
  m.points.goal = {0.0, 0.0, false};
  m.points.robots = {{1, {10.0, 20.0, true}}, {2, {-1.5, 3e5, false}}};
  return m;
}

void expect_points_eq(const ObserverPoints& a, const ObserverPoints& b) {
  auto eq = [](const PixelPoint& p, const PixelPoint& q) {
    EXPECT_EQ(p.x_px, q.x_px);
    EXPECT_EQ(p.y_px, q.y_px);
    EXPECT_EQ(p.valid, q.valid);
  };
  EXPECT_EQ(a.seq, b.seq);
  eq(a.marker_a, b.marker_a);
  eq(a.marker_b, b.marker_b);
  eq(a.goal, b.goal);
  ASSERT_EQ(a.robots.size(), b.robots.size());
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    EXPECT_EQ(a.robots[i].robot_id, b.robots[i].robot_id);
    eq(a.robots[i].point, b.robots[i].point);
  }
}

TEST(Datagram, ObserverPointsRoundTripExactly) {
  const Message m = observer_message();
  const auto bytes = encode(m, test_key(7));
  Message out;
  ASSERT_EQ(decode(bytes.data(), bytes.size(), test_key(7), &out), DecodeResult::kOk);
  EXPECT_EQ(out.type, PayloadType::kObserverPoints);
  EXPECT_EQ(out.sender_id, m.sender_id);
  EXPECT_EQ(out.session, m.session);
  EXPECT_EQ(out.seq, m.seq);
  EXPECT_EQ(out.send_time_us, m.send_time_us);
  EXPECT_EQ(out.capture_age_us, m.capture_age_us);
  expect_points_eq(out.points, m.points);
}

TEST(Datagram, StatusRoundTrip) {
  for (Status s : {Status::kInactive, Status::kWaiting, Status::kActive}) {
    Message m;
    m.type = PayloadType::kStatus;
    m.sender_id = 3;
    m.seq = 9;
    m.status = s;
    m.votes = static_cast<std::uint8_t>(2 + static_cast<int>(s));
    const auto bytes = encode(m, test_key(1));
    EXPECT_EQ(bytes.size(), kHeaderBytes + 2 + kMacBytes);  // flag, vote
    Message out;
    ASSERT_EQ(decode(bytes.data(), bytes.size(), test_key(1), &out), DecodeResult::kOk);
    EXPECT_EQ(out.status, s);
    EXPECT_EQ(out.votes, m.votes);
    EXPECT_EQ(out.version, kVersion);
    EXPECT_EQ(out.sender_id, 3);
  }
}

TEST(Datagram, AnOldVersionPeerIsRejectedByName) {
  Message m;
  m.type = PayloadType::kStatus;
  m.sender_id = 3;
  m.status = Status::kWaiting;
  const auto old = version_1_status(m, test_key(1));
  Message out;
  ASSERT_EQ(decode(old.data(), old.size(), test_key(1), &out), DecodeResult::kWrongVersion);
  EXPECT_EQ(out.version, 1);
  EXPECT_EQ(out.sender_id, 3);
  const std::string why = wrong_version_message(out);
  EXPECT_NE(why.find("version 1 from sender 3"), std::string::npos) << why;
  EXPECT_NE(why.find("reads version 2"), std::string::npos) << why;
  // Signed with another key it is just unauthenticated: a stranger cannot claim a version.
  EXPECT_EQ(decode(old.data(), old.size(), test_key(2), &out), DecodeResult::kUnauthenticated);
}

TEST(Datagram, AStatusWithoutItsVoteIsMalformed) {
  Message m;
  m.type = PayloadType::kStatus;
  auto bytes = version_1_status(m, test_key(1));
  bytes[4] = kVersion;  // a version-2 header on a version-1 payload (re-signed below)
  bytes.resize(kHeaderBytes + 1);
  std::uint8_t mac[kMacBytes];
  crypto_auth_hmacsha256(mac, bytes.data(), bytes.size(), test_key(1).bytes.data());
  bytes.insert(bytes.end(), mac, mac + kMacBytes);
  Message out;
  EXPECT_EQ(decode(bytes.data(), bytes.size(), test_key(1), &out), DecodeResult::kMalformed);
}

TEST(Datagram, LayoutIsLittleEndianByteByByte) {
  const auto bytes = encode(observer_message(), test_key(7));
  EXPECT_EQ(bytes[0], 'C');
  EXPECT_EQ(bytes[1], 'O');
  EXPECT_EQ(bytes[2], 'O');
  EXPECT_EQ(bytes[3], 'P');
  EXPECT_EQ(bytes[4], kVersion);
  EXPECT_EQ(bytes[5], 1);  // observer points
  EXPECT_EQ(bytes[6], 0x34);
  EXPECT_EQ(bytes[7], 0x12);
  EXPECT_EQ(bytes[8], 0xBE);
  EXPECT_EQ(bytes[11], 0xCA);
  EXPECT_EQ(bytes[12], 0x04);
  EXPECT_EQ(bytes[15], 0x01);
  const std::size_t payload = bytes[24] | bytes[25] << 8;
  EXPECT_EQ(bytes.size(), kHeaderBytes + payload + kMacBytes);
  // Payload begins with the capture age, 33000 = 0x80E8.
  EXPECT_EQ(bytes[26], 0xE8);
  EXPECT_EQ(bytes[27], 0x80);
}

TEST(Datagram, EveryTruncationIsMalformed) {
  const auto bytes = encode(observer_message(), test_key(7));
  Message out;
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    EXPECT_EQ(decode(bytes.data(), n, test_key(7), &out), DecodeResult::kMalformed) << n;
  }
  EXPECT_EQ(decode(nullptr, 0, test_key(7), &out), DecodeResult::kMalformed);
}

TEST(Datagram, OversizedAndPaddedAreMalformed) {
  auto bytes = encode(observer_message(), test_key(7));
  bytes.push_back(0);  // length no longer matches the header
  Message out;
  EXPECT_EQ(decode(bytes.data(), bytes.size(), test_key(7), &out), DecodeResult::kMalformed);
  std::vector<std::uint8_t> huge(kMaxDatagramBytes + 1, 0);
  EXPECT_EQ(decode(huge.data(), huge.size(), test_key(7), &out), DecodeResult::kMalformed);
}

TEST(Datagram, WrongKeyAndTamperingAreUnauthenticated) {
  const auto bytes = encode(observer_message(), test_key(7));
  Message out;
  EXPECT_EQ(decode(bytes.data(), bytes.size(), test_key(8), &out), DecodeResult::kUnauthenticated);
  for (std::size_t i : {std::size_t(6), std::size_t(13), std::size_t(40), bytes.size() - 1}) {
    auto bad = bytes;
    bad[i] ^= 0x01;
    EXPECT_EQ(decode(bad.data(), bad.size(), test_key(7), &out), DecodeResult::kUnauthenticated)
        << "byte " << i;
  }
}

TEST(Datagram, BadMagicIsMalformedAndAnAlteredVersionUnauthenticated) {
  auto bytes = encode(observer_message(), test_key(7));
  Message out;
  auto bad = bytes;
  bad[0] = 'X';
  EXPECT_EQ(decode(bad.data(), bad.size(), test_key(7), &out), DecodeResult::kMalformed);
  bad = bytes;
  bad[4] = 1;  // the HMAC covers the version byte
  EXPECT_EQ(decode(bad.data(), bad.size(), test_key(7), &out), DecodeResult::kUnauthenticated);
}

TEST(Datagram, AuthenticPayloadNonsenseIsMalformed) {
  Message m = observer_message();
  m.points.marker_a.x_px = std::numeric_limits<double>::quiet_NaN();
  auto bytes = encode(m, test_key(7));
  Message out;
  EXPECT_EQ(decode(bytes.data(), bytes.size(), test_key(7), &out), DecodeResult::kMalformed);

  Message s;
  s.type = PayloadType::kStatus;
  s.status = static_cast<Status>(9);
  bytes = encode(s, test_key(7));
  EXPECT_EQ(decode(bytes.data(), bytes.size(), test_key(7), &out), DecodeResult::kMalformed);

  s.type = static_cast<PayloadType>(42);
  bytes = encode(s, test_key(7));
  EXPECT_EQ(decode(bytes.data(), bytes.size(), test_key(7), &out), DecodeResult::kMalformed);
}

TEST(Datagram, TooManyRobotsIsRefusedAtEncode) {
  Message m = observer_message();
  m.points.robots.resize(kMaxRobotPoints);
  EXPECT_LE(encode(m, test_key(7)).size(), kMaxDatagramBytes);
  m.points.robots.resize(kMaxRobotPoints + 1);
  EXPECT_THROW(encode(m, test_key(7)), std::invalid_argument);
}

TEST(Key, ParsesHexAndRejectsOthers) {
  const Key k =
      key_from_hex("  00112233445566778899aabbccddeeff00112233445566778899AABBCCDDEEFF\n");
  EXPECT_EQ(k.bytes[0], 0x00);
  EXPECT_EQ(k.bytes[1], 0x11);
  EXPECT_EQ(k.bytes[15], 0xFF);
  EXPECT_EQ(k.bytes[31], 0xFF);
  EXPECT_THROW(key_from_hex("0011"), std::runtime_error);
  EXPECT_THROW(key_from_hex(std::string(63, 'a') + "g"), std::runtime_error);
}

TEST(Key, FileErrorsNameTheFile) {
  try {
    load_key_file("/nonexistent/coop.key");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/coop.key"), std::string::npos);
  }
  const std::string path = ::testing::TempDir() + "bad.key";
  std::ofstream(path) << "not a key\n";
  EXPECT_THROW(load_key_file(path), std::runtime_error);
  std::ofstream(path) << std::string(64, 'a') << "\n";
  EXPECT_EQ(load_key_file(path).bytes[5], 0xAA);
}

TEST(Key, RandomKeysDiffer) {
  EXPECT_NE(random_key().bytes, random_key().bytes);
}

}  // namespace
}  // namespace net
}  // namespace coop
