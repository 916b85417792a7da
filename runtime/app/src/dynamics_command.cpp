#include "remora/app/dynamics_command.h"

#include <istream>
#include <ostream>

namespace remora {

int evaluate_json_lines(const std::function<nlohmann::json(const nlohmann::json&)>& evaluate,
                        std::istream& in, std::ostream& out, std::ostream& err) {
  int failures = 0;
  std::string text;
  for (long number = 1; std::getline(in, text); ++number) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank line
    try {
      out << evaluate(nlohmann::json::parse(text)).dump() << "\n";
    } catch (const std::exception& e) {
      ++failures;
      err << "remora dynamics: line " << number << ": " << e.what() << "\n";
      // The message may quote the line's bytes, invalid UTF-8 included: replaced, not thrown.
      out << nlohmann::json{{"line", number}, {"error", e.what()}}.dump(
                 -1, ' ', false, nlohmann::json::error_handler_t::replace)
          << "\n";
    }
  }
  out.flush();
  return failures;
}

}  // namespace remora
