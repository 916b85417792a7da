// Reading YAML input files with messages that name the file, the line and the field
// ("FILE:LINE: field 'a.b[2].c': what is wrong"). Shared by the vehicle file and the scenario
// file readers; yaml-cpp only.
#pragma once

#include <sys/stat.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <array>
#include <cmath>
#include <initializer_list>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace remora {

/// An error in an input file. what() reads "FILE:LINE: field 'a.b.c': what is wrong", or
/// "FILE: what is wrong" when it concerns the whole file (line 0: it could not be opened or read).
class InputFileError : public std::runtime_error {
 public:
  InputFileError(const std::string& file, int line, const std::string& field,
                 const std::string& message);
  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }  // 1-based; 0 when the file could not be read
  const std::string& field() const noexcept { return field_; }

 private:
  std::string file_;
  int line_;
  std::string field_;
};

/// Why `word` cannot name a C++ namespace or be part of a member name; empty when it can.
/// Refused: not [A-Za-z_][A-Za-z0-9_]*, longer than kMaxIdentifierLength, a C++ keyword, reserved
/// ('__' anywhere, '_' and a capital first).
std::string identifier_problem(const std::string& word);

/// The longest name (vehicle, thruster, scenario) an input file may give: names become file and
/// folder names, and a file name has at most 255 bytes.
inline constexpr std::size_t kMaxIdentifierLength = 128;

/// The largest vehicle or scenario file Remora reads (1 MiB; the shipped ones are below 10 kB).
inline constexpr std::uintmax_t kMaxInputFileBytes = 1u << 20;

/// The text of the input file at `path`. Throws Error(path, 0, "", why) when it does not exist or
/// cannot be opened, is a folder ("is a directory"), is not a regular file (a device such as
/// /dev/zero, a pipe: never read), or is larger than kMaxInputFileBytes; nothing is read then.
template <class Error>
std::string read_input_file(const std::string& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0)
    throw Error(path, 0, "", std::string("cannot open the file: ") + std::strerror(errno));
  if (S_ISDIR(info.st_mode)) throw Error(path, 0, "", "cannot read the file: it is a directory");
  if (!S_ISREG(info.st_mode))
    throw Error(path, 0, "", "cannot read the file: it is not a regular file");
  if (static_cast<std::uintmax_t>(info.st_size) > kMaxInputFileBytes)
    throw Error(path, 0, "",
                "cannot read the file: " + std::to_string(info.st_size) +
                    " bytes, more than the limit of " + std::to_string(kMaxInputFileBytes));
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw Error(path, 0, "",
                std::string("cannot open the file") +
                    (errno != 0 ? std::string(": ") + std::strerror(errno) : std::string()));
  std::string text(static_cast<std::size_t>(kMaxInputFileBytes) + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw Error(path, 0, "", "cannot read the file");
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxInputFileBytes)  // it grew while being read
    throw Error(path, 0, "",
                "cannot read the file: more than the limit of " +
                    std::to_string(kMaxInputFileBytes) + " bytes");
  return text;
}

namespace yaml {

// ---------------------------------------------------------------------------------------------
// Document access with error reporting

inline std::string trim(const std::string& text) {
  const char* space = " \t\r\n";
  const auto first = text.find_first_not_of(space);
  if (first == std::string::npos) return {};
  return text.substr(first, text.find_last_not_of(space) - first + 1);
}

inline std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Scalar: return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a sequence";
    case YAML::NodeType::Map: return "a map";
    default: return "an undefined node";
  }
}

// A node of the document with its dotted path and 1-based line, for messages.
struct Field {
  YAML::Node node;
  std::string path;
  int line;
};

inline int line_of(const YAML::Node& node, int fallback) {
  const int line = node.Mark().line;
  return line >= 0 ? line + 1 : fallback;
}

inline std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// The documents of a YAML text: the first as a node, how many there are (at most
// kMaxDocuments is counted) and the line where the second one's content starts. YAML::LoadAll
// is not used: on some malformed texts (yaml-cpp 0.7, a lone ",") it yields empty documents
// forever. Throws YAML::Exception on a syntax error.
inline constexpr int kMaxDocuments = 64;
struct Documents {
  YAML::Node first;
  int count = 0;
  int second_line = 0;  // 1-based; 0 when there is no second document
};

inline Documents load_documents(const std::string& text) {
  class Counter : public YAML::EventHandler {
   public:
    int count = 0;
    int second_line = 0;
    void OnDocumentStart(const YAML::Mark& mark) override {
      if (++count == 2) second_line = mark.line + 1;
      in_second_ = count == 2;
    }
    void OnDocumentEnd() override { in_second_ = false; }
    void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { content(mark); }
    void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { content(mark); }
    void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  const std::string&) override {
      content(mark);
    }
    void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                         YAML::EmitterStyle::value) override {
      content(mark);
    }
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                    YAML::EmitterStyle::value) override {
      content(mark);
    }
    void OnMapEnd() override {}

   private:
    void content(const YAML::Mark& mark) {  // the second document's first node, once
      if (in_second_ && mark.line >= 0) second_line = mark.line + 1;
      in_second_ = false;
    }
    bool in_second_ = false;
  };
  Documents documents;
  {
    std::istringstream in(text);
    YAML::Parser parser(in);
    Counter counter;
    while (counter.count < kMaxDocuments && parser.HandleNextDocument(counter)) {
    }
    documents.count = counter.count;
    documents.second_line = counter.second_line;
  }
  if (documents.count > 0) documents.first = YAML::Load(text);
  return documents;
}

// "got 2", or "got more than 63" when counting stopped at the limit.
inline std::string documents_found(const Documents& d) {
  return d.count >= kMaxDocuments ? "more than " + std::to_string(kMaxDocuments - 1)
                                  : std::to_string(d.count);
}

template <class Error>
class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}
  const std::string& file() const { return file_; }

  [[noreturn]] void fail(int line, const std::string& path, const std::string& message) const {
    throw Error(file_, line, path, message);
  }
  [[noreturn]] void fail(const Field& field, const std::string& message) const {
    fail(field.line, field.path, message);
  }

  // The documents of `text` (load_documents); a YAML syntax error is this reader's error, at the
  // line where the parser stopped.
  Documents documents(const std::string& text) const {
    try {
      return load_documents(text);
    } catch (const YAML::Exception& e) {
      fail(e.mark.line >= 0 ? e.mark.line + 1 : 1, "", "YAML syntax error: " + e.msg);
    }
  }

  void require_map(const Field& field) const {
    if (!field.node.IsMap()) fail(field, "expected a map, got " + describe(field.node));
  }

  // A map whose keys are all in `allowed` (no duplicates).
  void expect_map(const Field& field, std::initializer_list<const char*> allowed) const {
    require_map(field);
    std::set<std::string> seen;
    for (const auto& entry : field.node) {
      const YAML::Node key = entry.first;
      const int line = line_of(key, field.line);
      if (!key.IsScalar()) fail(line, field.path, "map keys must be plain words");
      const std::string& name = key.Scalar();
      if (!seen.insert(name).second) fail(line, join(field.path, name), "duplicate key");
      const bool known =
          std::any_of(allowed.begin(), allowed.end(), [&](const char* a) { return name == a; });
      if (!known) {
        std::string expected;
        for (const char* a : allowed) expected += std::string(expected.empty() ? "" : ", ") + a;
        fail(line, join(field.path, name), "unknown key; expected one of: " + expected);
      }
    }
  }

  // The value of `key` in a map already checked by expect_map, if present. An empty value
  // (`key:` and nothing) is reported at the key's line, not at the next token's.
  std::optional<Field> optional_child(const Field& map, const std::string& key) const {
    for (const auto& entry : map.node) {
      if (entry.first.Scalar() == key)
        return Field{entry.second, join(map.path, key),
                     entry.second.IsNull() ? line_of(entry.first, map.line)
                                           : line_of(entry.second, map.line)};
    }
    return std::nullopt;
  }

  // Same, required; a missing key is reported at the line of the map.
  Field child(const Field& map, const std::string& key) const {
    auto found = optional_child(map, key);
    if (!found) fail(map.line, join(map.path, key), "missing");
    return *found;
  }

  std::vector<Field> sequence(const Field& field) const {
    if (!field.node.IsSequence()) fail(field, "expected a sequence, got " + describe(field.node));
    std::vector<Field> items;
    for (std::size_t i = 0; i < field.node.size(); ++i) {
      const YAML::Node item = field.node[i];
      items.push_back(
          {item, field.path + "[" + std::to_string(i) + "]", line_of(item, field.line)});
    }
    return items;
  }

  double number(const Field& field) const {
    const YAML::Node& node = field.node;
    // A quoted or !!str scalar is a string even when it looks like a number.
    const bool string_tagged = node.Tag() == "!" || node.Tag() == "tag:yaml.org,2002:str";
    double value = 0.0;
    if (!node.IsScalar() || string_tagged || !YAML::convert<double>::decode(node, value))
      fail(field, "expected a number, got " + describe(node));
    if (!std::isfinite(value)) fail(field, "must be finite, got " + node.Scalar());
    return value;
  }

  std::string string(const Field& field) const {
    if (!field.node.IsScalar()) fail(field, "expected a string, got " + describe(field.node));
    return field.node.Scalar();
  }

  // An optional string: absent or null reads as empty.
  std::string optional_string(const Field& map, const std::string& key) const {
    const auto found = optional_child(map, key);
    if (!found || found->node.IsNull()) return {};
    return string(*found);
  }

  std::string identifier(const Field& field) const {
    std::string name = string(field);
    const std::string problem = identifier_problem(name);
    if (!problem.empty()) fail(field, problem);
    return name;
  }

  // A sequence of exactly N numbers.
  template <std::size_t N>
  std::array<double, N> numbers(const Field& field) const {
    if (!field.node.IsSequence() || field.node.size() != N)
      fail(field, "expected a sequence of " + std::to_string(N) + " numbers" +
                      (N == 3 ? " [x, y, z]" : "") + ", got " +
                      (field.node.IsSequence() ? std::to_string(field.node.size()) + " elements"
                                               : describe(field.node)));
    const std::vector<Field> items = sequence(field);
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = number(items[i]);
    return out;
  }

 private:
  std::string file_;
};

}  // namespace yaml
}  // namespace remora
