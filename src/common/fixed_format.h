#pragma once
/// @file printf("%.Nf") of a double without printf: the digits glibc's
/// printf and std::to_chars(fixed, N) give (the exact binary value rounded
/// half to even at N decimals), ~5x faster than std::to_chars for the
/// values a tracks CSV holds (|v| 10^N < 1e18, N <= 9); anything else goes to
/// std::to_chars. tests/unit/common/fixed_format_test.cpp compares the two.

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace laflector {

/// GCC's and Clang's 128-bit integer (an extension: __extension__ keeps -Wpedantic quiet).
__extension__ using UInt128 = unsigned __int128;

/// Writes v with `precision` decimals at p (at most 30 bytes for |v| 10^N < 1e18,
/// std::to_chars' length otherwise, which needs [p, end)); returns the end.
inline char* formatFixed(char* p, char* end, double v, int precision) {
  static constexpr uint64_t kPow10[] = {1,      10,      100,      1000,      10000,
                                        100000, 1000000, 10000000, 100000000, 1000000000};
  if (precision < 0 || precision > 9 || !(std::abs(v) * static_cast<double>(kPow10[precision]) < 1e18))
    // NaN, inf, huge (the scaled value must fit 64 bits): the library
    return std::to_chars(p, end, v, std::chars_format::fixed, precision).ptr;
  uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  const bool negative = (bits >> 63) != 0;
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  uint64_t mant = bits & ((uint64_t{1} << 52) - 1);
  int exp2;  // v = mant * 2^exp2
  if (biased == 0) {
    exp2 = -1074;  // subnormal (or zero)
  } else {
    mant |= uint64_t{1} << 52;
    exp2 = biased - 1075;
  }
  // q = round-half-even(mant * 10^precision * 2^exp2), exactly.
  const UInt128 scaled = static_cast<UInt128>(mant) * kPow10[precision];
  uint64_t q;
  if (exp2 >= 0) {
    q = static_cast<uint64_t>(scaled << exp2);  // an integer, v * 10^precision < 1e18: no overflow
  } else if (-exp2 >= 127) {
    q = 0;  // below 2^-74: far under half a unit of the last decimal
  } else {
    const int s = -exp2;
    const UInt128 one = 1;
    const UInt128 rest = scaled & ((one << s) - 1);
    const UInt128 half = one << (s - 1);
    q = static_cast<uint64_t>(scaled >> s);
    if (rest > half || (rest == half && (q & 1))) ++q;
  }
  if (negative) *p++ = '-';
  const uint64_t unit = kPow10[precision];
  p = std::to_chars(p, end, q / unit).ptr;
  if (precision > 0) {
    *p++ = '.';
    uint64_t frac = q % unit;
    for (int i = precision; i-- > 0;) {
      p[i] = static_cast<char>('0' + frac % 10);
      frac /= 10;
    }
    p += precision;
  }
  return p;
}

}  // namespace laflector
