// The report's Mustache templates (templates/report/*.mustache, embedded in the library at build
// time): they hold the report's headings, paragraphs and table layouts; the C++ side computes the
// numbers and the cells and hands them over as kainjow mustache data.
#pragma once

#include <kainjow/mustache.hpp>

#include <string>
#include <vector>

namespace remora {

/// The names of the report's templates: templates/report/NAME.mustache.
std::vector<std::string> report_template_names();

/// The text of the report template `name`. Throws std::runtime_error naming it when there is
/// none.
std::string report_template_text(const std::string& name);

/// How a template writes {{name}}: as it is (Markdown), or HTML-escaped (html_escape()).
/// {{{name}}} writes it as it is in both.
enum class TemplateEscape { none, html };

/// The report template `name` rendered with `data`. Throws std::runtime_error naming the template
/// when there is none or when it does not parse or render.
std::string render_report_template(const std::string& name, const kainjow::mustache::data& data,
                                   TemplateEscape escape = TemplateEscape::none);

/// A one-paragraph report template rendered as render_report_template() does, without the line
/// break that ends its file.
std::string render_report_line(const std::string& name, const kainjow::mustache::data& data);

/// `text`, a template called `name` in error messages, rendered as render_report_template does.
std::string render_template_text(const std::string& name, const std::string& text,
                                 const kainjow::mustache::data& data,
                                 TemplateEscape escape = TemplateEscape::none);

/// A list of the values for a {{#name}}...{{/name}} section.
kainjow::mustache::data template_list(const std::vector<kainjow::mustache::data>& items);
/// A list of strings, each {{.}} inside its section.
kainjow::mustache::data template_strings(const std::vector<std::string>& items);

}  // namespace remora
