#include "remora/app/report_templates.h"

#include "remora/app/report.h"

#include <stdexcept>
#include <string_view>
#include <utility>

namespace remora {

namespace detail {
// Generated from templates/report/*.mustache by cmake/EmbedReportTemplates.cmake.
std::vector<std::pair<std::string_view, std::string_view>> embedded_report_templates();
}  // namespace detail

namespace mu = kainjow::mustache;

std::vector<std::string> report_template_names() {
  std::vector<std::string> names;
  for (const auto& entry : detail::embedded_report_templates()) names.emplace_back(entry.first);
  return names;
}

std::string report_template_text(const std::string& name) {
  for (const auto& [stored, text] : detail::embedded_report_templates())
    if (stored == name) return std::string(text);
  throw std::runtime_error("report template " + name + ".mustache: no such template");
}

std::string render_report_template(const std::string& name, const mu::data& data,
                                   TemplateEscape escape) {
  return render_template_text(name, report_template_text(name), data, escape);
}

std::string render_report_line(const std::string& name, const mu::data& data) {
  std::string text = render_report_template(name, data);
  if (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

std::string render_template_text(const std::string& name, const std::string& text,
                                 const mu::data& data, TemplateEscape escape) {
  const auto fail = [&](const std::string& why) {
    return std::runtime_error("report template " + name + ".mustache: " + why);
  };
  mu::mustache tmpl(text);
  if (!tmpl.is_valid()) throw fail(tmpl.error_message());
  if (escape == TemplateEscape::html)
    tmpl.set_custom_escape(html_escape);
  else
    tmpl.set_custom_escape([](const std::string& s) { return s; });
  // The data pushed onto a context here, not by mu::context's constructor, which calls the
  // virtual push() while it constructs (clang-analyzer-optin.cplusplus.VirtualCall).
  mu::context<std::string> context;
  context.push(&data);
  std::string out = tmpl.render(context);
  if (!tmpl.is_valid()) throw fail(tmpl.error_message());
  return out;
}

mu::data template_list(const std::vector<mu::data>& items) {
  mu::data list{mu::data::type::list};
  for (const mu::data& item : items) list.push_back(item);
  return list;
}

mu::data template_strings(const std::vector<std::string>& items) {
  mu::data list{mu::data::type::list};
  for (const std::string& item : items) list.push_back(mu::data(item));
  return list;
}

}  // namespace remora
