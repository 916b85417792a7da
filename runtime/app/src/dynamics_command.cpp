#include "remora/app/dynamics_command.h"

#include <cerrno>
#include <cstring>
#include <istream>
#include <ostream>

namespace remora {

namespace {

// Text that may hold any bytes (a parser's message quoting the input) as valid UTF-8: invalid
// sequences become U+FFFD, so that the error reply can always be written as JSON.
std::string safe_text(const std::string& text) {
  const std::string quoted =
      nlohmann::json(text).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return nlohmann::json::parse(quoted).get<std::string>();
}

void check_written(std::ostream& out) {
  if (!out) {
    const int error = errno;
    throw std::runtime_error(std::string("cannot write the output") +
                             (error != 0 ? std::string(": ") + std::strerror(error)
                                         : std::string(" (a full disk or a closed pipe?)")));
  }
}

}  // namespace

int evaluate_json_lines(const std::function<nlohmann::json(const nlohmann::json&)>& evaluate,
                        std::istream& in, std::ostream& out, std::ostream& err) {
  int failures = 0;
  std::string text;
  for (long number = 1; std::getline(in, text); ++number) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank line
    std::string reply;
    try {
      // The answer is formatted completely before anything is written: a line that fails
      // midway writes only its error object.
      reply = evaluate(nlohmann::json::parse(text))
                  .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    } catch (const std::exception& e) {
      ++failures;
      const std::string message = safe_text(e.what());
      err << "remora dynamics: line " << number << ": " << message << "\n";
      reply = nlohmann::json{{"line", number}, {"error", message}}.dump();
    }
    errno = 0;
    out << reply << "\n";
    check_written(out);
  }
  errno = 0;
  out.flush();
  check_written(out);
  return failures;
}

}  // namespace remora
