// Little-endian byte (de)serialisation into fixed buffers, for the robots' wire formats.
// Both robots (the A1's controller board, the Go2's ARM/x86 PCs) are little-endian; the
// helpers write bytes explicitly so the encoding does not depend on the host's struct
// packing or byte order. Bounds are the caller's: offsets come from constexpr layouts
// whose sizes are static_asserted against the buffer sizes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace quadmpc::robot {

inline void PutU8(std::uint8_t* buffer, std::size_t offset, std::uint8_t value) {
  buffer[offset] = value;
}
inline void PutU16(std::uint8_t* buffer, std::size_t offset, std::uint16_t value) {
  buffer[offset] = static_cast<std::uint8_t>(value);
  buffer[offset + 1] = static_cast<std::uint8_t>(value >> 8);
}
inline void PutU32(std::uint8_t* buffer, std::size_t offset, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) buffer[offset + i] = static_cast<std::uint8_t>(value >> (8 * i));
}
inline void PutF32(std::uint8_t* buffer, std::size_t offset, float value) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  PutU32(buffer, offset, bits);
}

inline std::uint8_t GetU8(const std::uint8_t* buffer, std::size_t offset) { return buffer[offset]; }
inline std::uint16_t GetU16(const std::uint8_t* buffer, std::size_t offset) {
  return static_cast<std::uint16_t>(buffer[offset] | (buffer[offset + 1] << 8));
}
inline std::uint32_t GetU32(const std::uint8_t* buffer, std::size_t offset) {
  std::uint32_t value = 0;
  for (int i = 3; i >= 0; --i) value = (value << 8) | buffer[offset + i];
  return value;
}
inline float GetF32(const std::uint8_t* buffer, std::size_t offset) {
  const std::uint32_t bits = GetU32(buffer, offset);
  float value = 0.0f;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

}  // namespace quadmpc::robot
