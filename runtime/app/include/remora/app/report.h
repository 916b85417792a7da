// The report of `remora paper`: DIR/report.html, self-contained (inline CSS, figures
// referenced by file name in DIR), and DIR/report.md with the same content — the figures, Table 3
// ours (under both readings of the ±15 %) beside the paper's, the section-5 observations beside
// what we measured, the campaign summary and its files, the seeds and the parameter draw, and the
// command that reproduces it all.
#pragma once

#include <string>

#include "remora/app/figures.h"
#include "remora/app/paper.h"

namespace remora {

/// Writes DIR/report.md and DIR/report.html (each atomically). `command` is the exact command
/// line that reproduces the folder, shown verbatim. Figures missing from `figures` are not
/// referenced; `figures.skipped_reason` is shown instead.
void write_paper_report(const PaperResults& results, const FigureReport& figures,
                        const std::string& out_dir, const std::string& command);

/// A small Markdown subset to HTML, for paper_report()'s text: `#` headings, `|` tables (a `|`
/// inside the last cell of a row stays text), `- ` lists, paragraphs, `code` and **bold**.
std::string markdown_to_html(const std::string& markdown);

/// `text` with &, <, >, " escaped for HTML.
std::string html_escape(const std::string& text);

}  // namespace remora
