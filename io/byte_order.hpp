#pragma once
// Loads and stores of fixed-width values in a chosen byte order. Every
// on-disk integer and float goes through these, so the files are the same
// on little- and big-endian hosts.
#include <bit>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace sspc::io {

template <class T>
T byte_swap(T value) {
  static_assert(std::is_trivially_copyable_v<T>);
  if constexpr (sizeof(T) == 1) {
    return value;
  } else {
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) {
      const unsigned char t = bytes[i];
      bytes[i] = bytes[sizeof(T) - 1 - i];
      bytes[sizeof(T) - 1 - i] = t;
    }
    std::memcpy(&value, bytes, sizeof(T));
    return value;
  }
}

// Reads a T stored in big-endian (kBig) or little-endian order at `p`.
template <class T, bool kBig>
T load(const std::uint8_t* p) {
  T value;
  std::memcpy(&value, p, sizeof(T));
  constexpr bool kNativeBig = std::endian::native == std::endian::big;
  if constexpr (kBig != kNativeBig) value = byte_swap(value);
  return value;
}

template <class T, bool kBig>
void store(std::uint8_t* p, T value) {
  constexpr bool kNativeBig = std::endian::native == std::endian::big;
  if constexpr (kBig != kNativeBig) value = byte_swap(value);
  std::memcpy(p, &value, sizeof(T));
}

template <class T>
T load_le(const std::uint8_t* p) {
  return load<T, false>(p);
}

template <class T>
void store_le(std::uint8_t* p, T value) {
  store<T, false>(p, value);
}

}  // namespace sspc::io
