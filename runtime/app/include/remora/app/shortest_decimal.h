// The text of a double in the time series: the shortest decimal that reads back as the same
// double, laid out exactly as fmt's "{}" lays it out.
#pragma once

namespace remora {

/// The widest text write_shortest_decimal writes: "-2.2250738585072014e-308".
inline constexpr int kShortestDecimalWidest = 24;
/// The room write_shortest_decimal needs at `out`: it copies digits in fixed-size pieces, so it
/// may write scratch bytes past the end it returns, up to this many from `out`.
inline constexpr int kShortestDecimalRoom = 48;

/// Writes `value` at `out` as fmt::format("{}", value) does, byte for byte: the shortest digits
/// that round-trip (fmt's Dragonbox), in fixed notation when the decimal exponent of the first
/// digit is in [-4, 16) and in exponent notation ("1e-05", "1.5e+16") otherwise; "inf", "-inf",
/// "nan". Returns one past the last character (at most kShortestDecimalWidest; no terminating
/// zero); `out` must have room for kShortestDecimalRoom. The same digits as fmt, with fmt's
/// general layout code (locale, padding, grouping) replaced by the one layout the CSV uses: about
/// half of fmt's instructions per value (docs/performance.md).
char* write_shortest_decimal(double value, char* out);

}  // namespace remora
