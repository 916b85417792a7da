#include "remora/app/shortest_decimal.h"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace remora {

namespace {

// "00" … "99".
constexpr char kTwoDigits[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// The two digits of n < 100.
const char* two_digits(std::uint32_t n) { return kTwoDigits + std::size_t{2} * n; }

}  // namespace

char* write_shortest_decimal(double value, char* out) {
  if (!std::isfinite(value)) return fmt::format_to(out, "{}", value);  // "inf", "-inf", "nan"
  if (std::signbit(value)) {
    *out++ = '-';
    value = -value;
  }
  if (value == 0) {
    *out++ = '0';
    return out;
  }
  // The shortest digits that read back as `value` (C++17's std::to_chars, scientific:
  // "d[.ddd]e±XX"): value = 0.d…d × 10^(first_digit_exponent + 1), at most 17 digits.
  char scientific[32];
  const char* const end = std::to_chars(scientific, scientific + sizeof scientific, value,
                                        std::chars_format::scientific)
                              .ptr;
  // The digits, then room for the fixed-size copies below to read past them.
  char digits[17 + 17] = {};
  int size = 0;
  const char* p = scientific;
  digits[size++] = *p++;
  if (*p == '.')
    for (++p; *p != 'e'; ++p) digits[size++] = *p;
  ++p;  // 'e'
  const bool negative_exponent = *p++ == '-';
  int first_digit_exponent = 0;  // fmt's output_exp
  for (; p < end; ++p) first_digit_exponent = 10 * first_digit_exponent + (*p - '0');
  if (negative_exponent) first_digit_exponent = -first_digit_exponent;
  const char* const first = digits;
  const int exponent = first_digit_exponent - (size - 1);  // value = digits × 10^exponent

  if (first_digit_exponent < -4 || first_digit_exponent >= 16) {
    // d[.ddd]e±XX: the point only if more digits follow; at least two exponent digits.
    out[0] = first[0];
    if (size > 1) {
      out[1] = '.';
      std::memcpy(out + 2, first + 1, 16);
      out += size + 1;
    } else {
      out += 1;
    }
    *out++ = 'e';
    int e = first_digit_exponent;
    *out++ = e < 0 ? '-' : '+';
    if (e < 0) e = -e;
    if (e >= 100) {
      *out++ = static_cast<char>('0' + e / 100);
      e %= 100;
    }
    std::memcpy(out, two_digits(static_cast<std::uint32_t>(e)), 2);
    return out + 2;
  }
  std::memcpy(out, first, 17);
  if (exponent >= 0) {  // 1234e2 → 123400 (size + exponent ≤ 16)
    out += size;
    std::memset(out, '0', static_cast<std::size_t>(exponent));
    return out + exponent;
  }
  const int integer_digits = size + exponent;
  if (integer_digits > 0) {  // 1234e-2 → 12.34
    out[integer_digits] = '.';
    std::memcpy(out + integer_digits + 1, first + integer_digits, 16);
    return out + size + 1;
  }
  // 1234e-6 → 0.001234 (at most four zeros after the point)
  out[0] = '0';
  out[1] = '.';
  std::memset(out + 2, '0', 4);
  out += 2 - integer_digits;
  std::memcpy(out, first, 17);
  return out + size;
}

}  // namespace remora
