#include "remora/vehicle_file/yaml_reader.h"

#include <iterator>
#include <sstream>

namespace remora {

namespace {

std::string format_error(const std::string& file, int line, const std::string& field,
                         const std::string& message) {
  // Line 0: the file as a whole (it could not be opened or read), so no line is named.
  std::string text = line > 0 ? file + ":" + std::to_string(line) + ": " : file + ": ";
  if (!field.empty()) text += "field '" + field + "': ";
  return text + message;
}

// ---------------------------------------------------------------------------------------------
// Names

bool is_cpp_keyword(const std::string& word) {
  // C++20 keywords and alternative operator tokens.
  static const std::set<std::string> keywords = [] {
    std::istringstream list(
        "alignas alignof and and_eq asm auto bitand bitor bool break case catch char char8_t "
        "char16_t char32_t class compl concept const consteval constexpr constinit const_cast "
        "continue co_await co_return co_yield decltype default delete do double dynamic_cast "
        "else enum explicit export extern false float for friend goto if inline int long "
        "mutable namespace new noexcept not not_eq nullptr operator or or_eq private protected "
        "public register reinterpret_cast requires return short signed sizeof static "
        "static_assert static_cast struct switch template this thread_local throw true try "
        "typedef typeid typename union unsigned using virtual void volatile wchar_t while xor "
        "xor_eq");
    return std::set<std::string>(std::istream_iterator<std::string>(list),
                                 std::istream_iterator<std::string>());
  }();
  return keywords.count(word) != 0;
}

bool is_c_identifier(const std::string& word) {
  const auto is_alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
  const auto is_digit = [](char c) { return c >= '0' && c <= '9'; };
  if (word.empty() || !(is_alpha(word[0]) || word[0] == '_')) return false;
  return std::all_of(word.begin(), word.end(),
                     [&](char c) { return is_alpha(c) || is_digit(c) || c == '_'; });
}

}  // namespace

std::string identifier_problem(const std::string& word) {
  if (!is_c_identifier(word))
    return "must be a C identifier ([A-Za-z_][A-Za-z0-9_]*), got '" +
           (word.size() > 64
                ? word.substr(0, 64) + "...' (" + std::to_string(word.size()) + " characters)"
                : word + "'");
  if (word.size() > kMaxIdentifierLength)
    return "is " + std::to_string(word.size()) + " characters long; at most " +
           std::to_string(kMaxIdentifierLength) + " are allowed";
  if (is_cpp_keyword(word)) return "'" + word + "' is a C++ keyword";
  if (word.find("__") != std::string::npos ||
      (word.size() > 1 && word[0] == '_' && word[1] >= 'A' && word[1] <= 'Z'))
    return "'" + word + "' is reserved in C++ (contains '__' or starts with '_' and a capital)";
  return {};
}

InputFileError::InputFileError(const std::string& file, int line, const std::string& field,
                               const std::string& message)
    : std::runtime_error(format_error(file, line, field, message)),
      file_(file),
      line_(line),
      field_(field) {}

}  // namespace remora
