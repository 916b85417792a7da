// Line breaking of the emitted text (docs/model.md, "The generator"): no generated line is longer
// than kMaxColumns. Code breaks between operands of + - * / (before the operator, so that a
// continuation line shows its sign) and after the commas of argument lists, preferring the
// shallowest parenthesis depth near the end of the line; comments break between words. Both are
// pure functions of the text, so the output stays as deterministic as the expressions.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace remora::gen {

inline constexpr std::size_t kMaxColumns = 100;

/// Columns of a UTF-8 string: its code points (the emitted text has no wide characters).
std::size_t columns(const std::string& text);

struct CodeLayout {
  std::size_t indent = 0;          // columns before the first line
  std::size_t breakable_from = 0;  // no break before this byte of the text (e.g. past "M_(0, 1) =")
  std::size_t continuation = 0;    // column of continuation lines; 0: aligned as below
};

/// One logical line of code, indented and broken into lines of at most kMaxColumns where the
/// text allows; no trailing newline. Continuation lines start at layout.continuation, or when it
/// is 0 at the column of the text's first byte after breakable_from, or at indent + 4 when that
/// would leave too little room.
std::string break_code_line(const std::string& text, const CodeLayout& layout);

/// A statement "target = expression;": breaks only inside the expression and aligns continuation
/// lines with its first operand.
std::string break_statement(std::size_t indent, const std::string& statement);

/// A comment as lines prefix + text, broken between words so that each line has at most
/// kMaxColumns columns (a word longer than the room stays whole); continuation lines use
/// continuation_prefix.
std::vector<std::string> break_comment(const std::string& prefix, const std::string& text,
                                       const std::string& continuation_prefix);

}  // namespace remora::gen
