#include "line_breaking.h"

#include <algorithm>

namespace remora::gen {

std::size_t columns(const std::string& text) {
  std::size_t n = 0;
  for (const char c : text)
    if ((static_cast<unsigned char>(c) & 0xC0) != 0x80) ++n;
  return n;
}

namespace {

// A place where a line may end: the line keeps text[.., end) and the next one starts at next.
struct BreakPoint {
  std::size_t end;
  std::size_t next;
  int rank;  // lower is a better place: twice the parenthesis depth, plus one before * and /
  std::size_t open;  // the innermost parenthesis open at the break; npos at depth 0
};

std::vector<BreakPoint> break_points(const std::string& s, std::size_t from) {
  std::vector<BreakPoint> points;
  std::vector<std::size_t> open;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    const bool binary = c == ' ' && i + 2 < s.size() && s[i + 2] == ' ';
    if (c == '(' || c == '[' || c == '{') open.push_back(i);
    if ((c == ')' || c == ']' || c == '}') && !open.empty()) open.pop_back();
    if (i < from) continue;
    const int depth = static_cast<int>(open.size());
    const std::size_t innermost = open.empty() ? std::string::npos : open.back();
    if (binary && (s[i + 1] == '+' || s[i + 1] == '-'))
      points.push_back({i, i + 1, 2 * depth, innermost});  // before a binary + or -
    else if (binary && (s[i + 1] == '*' || s[i + 1] == '/'))
      points.push_back({i, i + 1, 2 * depth + 1, innermost});  // before a binary * or /
    else if (c == ',' && i + 1 < s.size() && s[i + 1] == ' ')
      points.push_back({i + 1, i + 2, 2 * depth, innermost});  // after a comma
  }
  return points;
}

}  // namespace

namespace {

// The column of continuation lines outside parentheses: layout.continuation, or aligned with the
// text's first byte past breakable_from; indent + 4 where that leaves too little room (for
// the longest piece between two break points).
std::size_t continuation_column(const std::string& text, const CodeLayout& layout,
                                const std::vector<BreakPoint>& points) {
  std::size_t continuation = layout.continuation;
  if (continuation == 0) {
    std::size_t first = layout.breakable_from;
    while (first < text.size() && text[first] == ' ') ++first;
    continuation = layout.indent + columns(text.substr(0, first));
    if (continuation + 40 > kMaxColumns) continuation = layout.indent + 4;
  }
  std::size_t longest = 0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const std::size_t from = points[i].next;
    longest = std::max(longest, columns(text.substr(from, points[i + 1].end - from)));
  }
  if (!points.empty()) longest = std::max(longest, columns(text.substr(points.back().next)));
  if (continuation + longest > kMaxColumns && continuation > layout.indent + 4)
    continuation = layout.indent + 4;
  return continuation;
}

// Where the line that starts at byte `start` and column `column` ends, from break point k on:
// among the points whose line fits, the best ranked past the first 40% of the room (the
// rightmost of them), else the rightmost that fits, else the first one.
std::size_t choose_break(const std::string& text, const std::vector<BreakPoint>& points,
                         std::size_t k, std::size_t start, std::size_t column) {
  const std::size_t least = column + (kMaxColumns - column) * 2 / 5;
  std::size_t chosen = points.size(), rightmost = points.size();
  int best_rank = 0;
  for (std::size_t i = k; i < points.size(); ++i) {
    const std::size_t end_column = column + columns(text.substr(start, points[i].end - start));
    if (end_column > kMaxColumns) break;
    rightmost = i;
    if (end_column >= least && (chosen == points.size() || points[i].rank <= best_rank)) {
      chosen = i;
      best_rank = points[i].rank;
    }
  }
  if (chosen == points.size()) chosen = rightmost != points.size() ? rightmost : k;
  return chosen;
}

// The column of the line after break point `chosen`: inside parentheses opened past
// breakable_from, just after the opening one (as clang-format aligns) when that leaves room for
// the next piece; else `continuation`. `lines` holds the start byte and column of each line.
std::size_t next_line_column(const std::string& text, const CodeLayout& layout,
                             const std::vector<BreakPoint>& points, std::size_t chosen,
                             const std::vector<std::pair<std::size_t, std::size_t>>& lines,
                             std::size_t continuation) {
  const BreakPoint& b = points[chosen];
  if (b.open == std::string::npos || b.open < layout.breakable_from) return continuation;
  auto line = lines.begin();
  for (auto l = lines.begin(); l != lines.end() && l->first <= b.open; ++l) line = l;
  const std::size_t aligned =
      line->second + columns(text.substr(line->first, b.open - line->first)) + 1;
  const std::size_t piece_end = chosen + 1 < points.size() ? points[chosen + 1].end : text.size();
  if (aligned + 30 <= kMaxColumns &&
      aligned + columns(text.substr(b.next, piece_end - b.next)) <= kMaxColumns)
    return aligned;
  return continuation;
}

}  // namespace

std::string break_code_line(const std::string& text, const CodeLayout& layout) {
  const std::vector<BreakPoint> points = break_points(text, layout.breakable_from);
  const std::size_t continuation = continuation_column(text, layout, points);
  std::string out(layout.indent, ' ');
  std::size_t start = 0, column = layout.indent;
  std::vector<std::pair<std::size_t, std::size_t>> lines{{0, layout.indent}};  // start, column
  std::size_t k = 0;  // first break point not yet passed
  while (column + columns(text.substr(start)) > kMaxColumns) {
    while (k < points.size() && points[k].end <= start) ++k;
    if (k == points.size()) break;  // nothing left to break at
    const std::size_t chosen = choose_break(text, points, k, start, column);
    const std::size_t next_column =
        next_line_column(text, layout, points, chosen, lines, continuation);
    out += text.substr(start, points[chosen].end - start);
    out += "\n" + std::string(next_column, ' ');
    start = points[chosen].next;
    column = next_column;
    lines.emplace_back(start, column);
  }
  out += text.substr(start);
  return out;
}

std::string break_statement(std::size_t indent, const std::string& statement) {
  const std::size_t eq = statement.find(" = ");
  CodeLayout layout;
  layout.indent = indent;
  layout.breakable_from = eq == std::string::npos ? 0 : eq + 3;
  return break_code_line(statement, layout);
}

std::vector<std::string> break_comment(const std::string& prefix, const std::string& text,
                                       const std::string& continuation_prefix) {
  std::vector<std::string> words;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t j = std::min(text.find(' ', i), text.size());
    if (j > i) words.push_back(text.substr(i, j - i));
    i = j + 1;
  }
  std::vector<std::string> lines;
  std::string line = prefix;
  bool empty = true;
  for (const std::string& w : words) {
    if (!empty && columns(line) + 1 + columns(w) > kMaxColumns) {
      lines.push_back(line);
      line = continuation_prefix;
      empty = true;
    }
    line += (empty ? "" : " ") + w;
    empty = false;
  }
  lines.push_back(line);
  for (std::string& l : lines)
    while (!l.empty() && l.back() == ' ') l.pop_back();
  return lines;
}

}  // namespace remora::gen
