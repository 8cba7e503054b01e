#pragma once
// 16 bytes as one vector register, for checking frames a block at a time.
#include <bit>
#include <cstdint>
#include <cstring>

#include "drivers/xbus/byte_order.hpp"
#if defined(__SSE2__)
#include <emmintrin.h>  // SSE2: part of every x86-64
#endif

namespace rimu::xbus::bytes16 {

/// 16 bytes as one vector (GCC/Clang vector extension: SSE2 on x86-64, NEON on ARM);
/// +, &, |, ^ act byte by byte (+ mod 256).
typedef std::uint8_t Bytes16 __attribute__((vector_size(16)));

/// Reads 16 bytes from any address.
inline Bytes16 load(const std::uint8_t* p) {
  Bytes16 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

/// Builds a vector from 16 bytes in memory order.
inline Bytes16 from_bytes(const std::uint8_t (&b)[16]) { return load(b); }

/// True when any byte is not zero.
inline bool any(Bytes16 v) {
  std::uint64_t w[2];
  std::memcpy(w, &v, sizeof w);
  return (w[0] | w[1]) != 0;
}

/// Sum of the 16 bytes mod 256. Without SSE2: the even and the odd bytes of both words are added as
/// 16-bit lanes (each at most 4 * 255), and one multiplication by 0x0001000100010001 adds
/// the four lanes into the top one (the partial sums below it never carry out of a lane).
inline std::uint8_t total(Bytes16 v) {
#if defined(__SSE2__)
  // PSADBW against zero: the sums of the low and the high eight bytes.
  const __m128i s = _mm_sad_epu8(reinterpret_cast<__m128i>(v), _mm_setzero_si128());
  return static_cast<std::uint8_t>(_mm_cvtsi128_si32(s) + _mm_cvtsi128_si32(_mm_srli_si128(s, 8)));
#else
  std::uint64_t w[2];
  std::memcpy(w, &v, sizeof w);
  constexpr std::uint64_t even = 0x00FF00FF00FF00FFull;
  const std::uint64_t lanes = (w[0] & even) + ((w[0] >> 8) & even) + (w[1] & even) + ((w[1] >> 8) & even);
  return static_cast<std::uint8_t>((lanes * 0x0001000100010001ull) >> 48);
#endif
}

/// Three big-endian float32 at p[0..12) as doubles into out[0..3); reads p[0..16), so the
/// four bytes behind the values must be readable too.
inline void load_be_f32x3(const std::uint8_t* p, double* out) {
#if defined(__SSE2__)
  __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p));
  v = _mm_or_si128(_mm_slli_epi16(v, 8), _mm_srli_epi16(v, 8));  // swap the bytes of each half
  v = _mm_shufflehi_epi16(_mm_shufflelo_epi16(v, 0xB1), 0xB1);   // and the halves of each word
  const __m128 f = _mm_castsi128_ps(v);
  _mm_storeu_pd(out, _mm_cvtps_pd(f));
  _mm_store_sd(out + 2, _mm_cvtps_pd(_mm_movehl_ps(f, f)));
#else
  for (int i = 0; i < 3; ++i) out[i] = static_cast<double>(std::bit_cast<float>(load_be32(p + 4 * i)));
#endif
}

}  // namespace rimu::xbus::bytes16
