#include "coop/net/datagram.hpp"

#include <sodium.h>

#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace coop {
namespace net {
namespace {

static_assert(crypto_auth_hmacsha256_BYTES == kMacBytes, "HMAC-SHA256 is 32 bytes");
static_assert(crypto_auth_hmacsha256_KEYBYTES == sizeof(Key::bytes), "key is 32 bytes");

void ensure_sodium() {
  if (sodium_init() < 0) throw std::runtime_error("libsodium failed to initialise");
}

// Little-endian writer and bounds-checked reader: explicit bytes, never a struct memcpy.
class Writer {
 public:
  explicit Writer(std::vector<std::uint8_t>* out) : out_(out) {}
  void u8(std::uint8_t v) { out_->push_back(v); }
  void u16(std::uint16_t v) { put(v, 2); }
  void u32(std::uint32_t v) { put(v, 4); }
  void u64(std::uint64_t v) { put(v, 8); }
  void f64(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);  // the bit pattern only; byte order is ours
    u64(bits);
  }

 private:
  void put(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_->push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t>* out_;
};

class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size) : p_(data), left_(size) {}
  bool ok() const { return ok_; }
  std::size_t left() const { return left_; }
  std::uint8_t u8() { return static_cast<std::uint8_t>(get(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(get(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(get(4)); }
  std::uint64_t u64() { return get(8); }
  double f64() {
    const std::uint64_t bits = u64();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }

 private:
  std::uint64_t get(std::size_t n) {
    if (!ok_ || left_ < n) {
      ok_ = false;
      return 0;
    }
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(p_[i]) << (8 * i);
    p_ += n;
    left_ -= n;
    return v;
  }
  const std::uint8_t* p_;
  std::size_t left_;
  bool ok_ = true;
};

void write_point(Writer& w, const PixelPoint& p) {
  w.u8(p.valid ? 1 : 0);
  w.f64(p.x_px);
  w.f64(p.y_px);
}

bool read_point(Reader& r, PixelPoint* p) {
  const std::uint8_t valid = r.u8();
  p->x_px = r.f64();
  p->y_px = r.f64();
  p->valid = valid == 1;
  // Reject flags other than 0/1 and non-finite coordinates: nothing downstream expects NaN.
  return r.ok() && valid <= 1 && std::isfinite(p->x_px) && std::isfinite(p->y_px);
}

void write_payload(Writer& w, const Message& m) {
  if (m.type == PayloadType::kStatus) {
    w.u8(static_cast<std::uint8_t>(m.status));
    w.u8(m.votes);
    return;
  }
  w.u32(m.capture_age_us);
  w.u32(m.points.seq);
  write_point(w, m.points.marker_a);
  write_point(w, m.points.marker_b);
  write_point(w, m.points.goal);
  w.u8(static_cast<std::uint8_t>(m.points.robots.size()));
  for (const RobotPoint& rp : m.points.robots) {
    w.u16(static_cast<std::uint16_t>(rp.robot_id));
    write_point(w, rp.point);
  }
}

bool read_payload(Reader& r, Message* m) {
  if (m->type == PayloadType::kStatus) {
    const std::uint8_t s = r.u8();
    if (!r.ok() || s > static_cast<std::uint8_t>(Status::kActive)) return false;
    m->status = static_cast<Status>(s);
    m->votes = r.u8();
    return r.ok() && r.left() == 0;
  }
  m->capture_age_us = r.u32();
  m->points.seq = r.u32();
  if (!read_point(r, &m->points.marker_a) || !read_point(r, &m->points.marker_b) ||
      !read_point(r, &m->points.goal)) {
    return false;
  }
  const std::uint8_t n = r.u8();
  if (!r.ok() || n > kMaxRobotPoints) return false;
  m->points.robots.resize(n);
  for (RobotPoint& rp : m->points.robots) {
    rp.robot_id = r.u16();
    if (!read_point(r, &rp.point)) return false;
  }
  return r.left() == 0;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

Key key_from_hex(const std::string& text) {
  std::size_t b = 0, e = text.size();
  while (b < e && std::isspace(static_cast<unsigned char>(text[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(text[e - 1]))) --e;
  if (e - b != 64) {
    throw std::runtime_error("key must be 64 hexadecimal digits, got " + std::to_string(e - b) +
                             " characters");
  }
  Key key;
  for (std::size_t i = 0; i < 32; ++i) {
    const int hi = hex_value(text[b + 2 * i]), lo = hex_value(text[b + 2 * i + 1]);
    if (hi < 0 || lo < 0) throw std::runtime_error("key has a non-hexadecimal character");
    key.bytes[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  return key;
}

Key load_key_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read key file");
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return key_from_hex(text.str());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

Key random_key() {
  ensure_sodium();
  Key key;
  randombytes_buf(key.bytes.data(), key.bytes.size());
  return key;
}

std::vector<std::uint8_t> encode(const Message& m, const Key& key) {
  if (m.points.robots.size() > kMaxRobotPoints) {
    throw std::invalid_argument("datagram: more than 32 robot points");
  }
  ensure_sodium();
  std::vector<std::uint8_t> out;
  out.reserve(kMaxDatagramBytes);
  Writer w(&out);
  w.u32(kMagic);
  w.u8(kVersion);
  w.u8(static_cast<std::uint8_t>(m.type));
  w.u16(m.sender_id);
  w.u32(m.session);
  w.u32(m.seq);
  w.u64(static_cast<std::uint64_t>(m.send_time_us));
  w.u16(0);  // payload length, patched below
  write_payload(w, m);
  const std::size_t payload = out.size() - kHeaderBytes;
  out[24] = static_cast<std::uint8_t>(payload);
  out[25] = static_cast<std::uint8_t>(payload >> 8);
  std::uint8_t mac[kMacBytes];
  crypto_auth_hmacsha256(mac, out.data(), out.size(), key.bytes.data());
  out.insert(out.end(), mac, mac + kMacBytes);
  return out;
}

DecodeResult decode(const std::uint8_t* data, std::size_t size, const Key& key, Message* out) {
  if (data == nullptr || size < kHeaderBytes + kMacBytes || size > kMaxDatagramBytes) {
    return DecodeResult::kMalformed;
  }
  Reader header(data, kHeaderBytes);
  Message m;
  const std::uint32_t magic = header.u32();
  const std::uint8_t version = header.u8();
  const std::uint8_t type = header.u8();
  m.sender_id = header.u16();
  m.session = header.u32();
  m.seq = header.u32();
  m.send_time_us = static_cast<std::int64_t>(header.u64());
  const std::uint16_t payload = header.u16();
  if (magic != kMagic || kHeaderBytes + payload + kMacBytes != size) {
    return DecodeResult::kMalformed;
  }
  // Authenticate before looking at the payload (constant-time compare in libsodium).
  ensure_sodium();
  if (crypto_auth_hmacsha256_verify(data + kHeaderBytes + payload, data, kHeaderBytes + payload,
                                    key.bytes.data()) != 0) {
    return DecodeResult::kUnauthenticated;
  }
  m.version = version;
  if (version != kVersion) {
    m.type = static_cast<PayloadType>(type);
    *out = m;
    return DecodeResult::kWrongVersion;
  }
  if (type != static_cast<std::uint8_t>(PayloadType::kObserverPoints) &&
      type != static_cast<std::uint8_t>(PayloadType::kStatus)) {
    return DecodeResult::kMalformed;
  }
  m.type = static_cast<PayloadType>(type);
  Reader body(data + kHeaderBytes, payload);
  if (!read_payload(body, &m)) return DecodeResult::kMalformed;
  *out = m;
  return DecodeResult::kOk;
}

std::string wrong_version_message(const Message& header) {
  return "datagram version " + std::to_string(header.version) + " from sender " +
         std::to_string(header.sender_id) + " rejected: this build reads version " +
         std::to_string(kVersion) +
         " only (version 2 added the push vote to the status flag); run the same build on every "
         "robot and the Observer";
}

}  // namespace net
}  // namespace coop
