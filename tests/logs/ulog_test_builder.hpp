#pragma once
// Builds ULog bytes in memory, message by message, written from the format description
// (docs.px4.io "ULog File Format") independently of the reader, so tests can check the reader
// against files whose every value is known.

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace flemc::test {

class ULogBuilder {
 public:
  explicit ULogBuilder(std::uint64_t start_timestamp_us = 1000)
      : bytes_{0x55, 0x4c, 0x6f, 0x67, 0x01, 0x12, 0x35, /*version*/ 0x01} {
    put(bytes_, start_timestamp_us);
  }

  template <typename T>
  static void put(std::vector<std::uint8_t>& out, T value) {
    std::uint8_t raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));  // the test machines are little endian, as ULog is
    out.insert(out.end(), raw, raw + sizeof(T));
  }
  static void put(std::vector<std::uint8_t>& out, const std::string& s) {
    out.insert(out.end(), s.begin(), s.end());
  }

  /// Appends a message with the given type and payload; returns its file offset.
  std::size_t message(char type, const std::vector<std::uint8_t>& payload) {
    const std::size_t offset = bytes_.size();
    put(bytes_, static_cast<std::uint16_t>(payload.size()));
    bytes_.push_back(static_cast<std::uint8_t>(type));
    bytes_.insert(bytes_.end(), payload.begin(), payload.end());
    return offset;
  }

  std::size_t flagBits(std::uint8_t incompat0 = 0, std::uint64_t appended0 = 0,
                       std::uint8_t compat0 = 0, std::uint8_t incompat1 = 0) {
    std::vector<std::uint8_t> p(16, 0);
    p[0] = compat0;
    p[8] = incompat0;
    p[9] = incompat1;
    put(p, appended0);
    put(p, std::uint64_t{0});
    put(p, std::uint64_t{0});
    return message('B', p);
  }

  /// Offset of appended_offsets[0] inside the file (flag bits must be the first message).
  static constexpr std::size_t kAppendedOffset0Position = 16 + 3 + 16;

  std::size_t format(const std::string& text) {
    std::vector<std::uint8_t> p;
    put(p, text);
    return message('F', p);
  }

  std::size_t keyValue(char type, const std::string& key, const std::vector<std::uint8_t>& value,
                       int prefix = -1) {
    std::vector<std::uint8_t> p;
    if (prefix >= 0) p.push_back(static_cast<std::uint8_t>(prefix));
    p.push_back(static_cast<std::uint8_t>(key.size()));
    put(p, key);
    p.insert(p.end(), value.begin(), value.end());
    return message(type, p);
  }

  std::size_t infoString(const std::string& name, const std::string& value) {
    std::vector<std::uint8_t> v(value.begin(), value.end());
    return keyValue('I', "char[" + std::to_string(value.size()) + "] " + name, v);
  }
  std::size_t infoUInt32(const std::string& name, std::uint32_t value) {
    std::vector<std::uint8_t> v;
    put(v, value);
    return keyValue('I', "uint32_t " + name, v);
  }
  std::size_t multiInfo(const std::string& name, const std::string& piece, bool continued) {
    std::vector<std::uint8_t> v(piece.begin(), piece.end());
    return keyValue('M', "char[" + std::to_string(piece.size()) + "] " + name, v, continued ? 1 : 0);
  }
  std::size_t paramFloat(const std::string& name, float value) {
    std::vector<std::uint8_t> v;
    put(v, value);
    return keyValue('P', "float " + name, v);
  }
  std::size_t paramInt(const std::string& name, std::int32_t value) {
    std::vector<std::uint8_t> v;
    put(v, value);
    return keyValue('P', "int32_t " + name, v);
  }
  std::size_t defaultParamInt(std::uint8_t types, const std::string& name, std::int32_t value) {
    std::vector<std::uint8_t> v;
    put(v, value);
    return keyValue('Q', "int32_t " + name, v, types);
  }

  std::size_t subscribe(std::uint8_t multi_id, std::uint16_t msg_id, const std::string& name) {
    std::vector<std::uint8_t> p{multi_id};
    put(p, msg_id);
    put(p, name);
    return message('A', p);
  }
  std::size_t unsubscribe(std::uint16_t msg_id) {
    std::vector<std::uint8_t> p;
    put(p, msg_id);
    return message('R', p);
  }
  std::size_t data(std::uint16_t msg_id, const std::vector<std::uint8_t>& body) {
    std::vector<std::uint8_t> p;
    put(p, msg_id);
    p.insert(p.end(), body.begin(), body.end());
    return message('D', p);
  }
  std::size_t logString(std::uint8_t level, std::uint64_t t_us, const std::string& text) {
    std::vector<std::uint8_t> p{level};
    put(p, t_us);
    put(p, text);
    return message('L', p);
  }
  std::size_t taggedLogString(std::uint8_t level, std::uint16_t tag, std::uint64_t t_us,
                              const std::string& text) {
    std::vector<std::uint8_t> p{level};
    put(p, tag);
    put(p, t_us);
    put(p, text);
    return message('C', p);
  }
  std::size_t sync() {
    return message('S', {0x2F, 0x73, 0x13, 0x20, 0x25, 0x0C, 0xBB, 0x12});
  }
  std::size_t dropout(std::uint16_t ms) {
    std::vector<std::uint8_t> p;
    put(p, ms);
    return message('O', p);
  }

  std::vector<std::uint8_t>& bytes() { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

}  // namespace flemc::test
