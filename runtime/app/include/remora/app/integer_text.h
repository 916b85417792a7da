// Integers written as text: the one reader of every integer option (seeds, runs, shards, jobs,
// draws), of the command line and the Python module alike, and of a campaign row's integer
// fields. Plain decimal digits only: no sign, space, exponent or fraction ("+3", " 3", "1e3" and
// "3.0" are not integers here), and a value that does not fit the type is refused, never wrapped.
#pragma once

#include <charconv>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>

namespace remora {

/// The value of `text` when it is a plain decimal integer that fits `Integer`, else nothing.
/// A leading '-' is read for a signed `Integer` only.
template <class Integer>
std::optional<Integer> read_integer(std::string_view text) {
  const bool negative = !text.empty() && text.front() == '-';
  const std::string_view digits = negative ? text.substr(1) : text;
  if (digits.empty() || digits.front() < '0' || digits.front() > '9') return std::nullopt;
  if (negative && !std::is_signed_v<Integer>) return std::nullopt;
  Integer value{};
  const char* first = text.data();
  const char* last = first + text.size();
  const auto [end, error] = std::from_chars(first, last, value);
  if (error != std::errc() || end != last) return std::nullopt;
  return value;
}

/// The integer `text` gives for `what` (an option's name: "--runs", "runs"), in [low, high];
/// else std::invalid_argument "WHAT: must be an integer in [LOW, HIGH], got 'TEXT'".
template <class Integer>
Integer parse_integer(const std::string& text, const std::string& what, Integer low, Integer high) {
  const std::optional<Integer> value = read_integer<Integer>(text);
  if (!value || *value < low || *value > high)
    throw std::invalid_argument(what + ": must be an integer in [" + std::to_string(low) + ", " +
                                std::to_string(high) + "], got '" + text + "'");
  return *value;
}

}  // namespace remora
