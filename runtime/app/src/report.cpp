#include "remora/app/report.h"

#include <md4c-html.h>

#include <fmt/format.h>

#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <vector>

#include "remora/app/figures.h"
#include "remora/app/time_series.h"

#ifndef REMORA_VERSION
#define REMORA_VERSION "unknown"
#endif

namespace remora {

namespace fs = std::filesystem;

namespace {

// What the paper says about its figures (section 5.2), to read beside ours.
const std::map<std::string, std::string> kPaperSays = {
    {"Figure 5",
     "§5.2.1, Figure 5 (no disturbance): K_11 rises from K_min to 4.7 during t ∈ [0, 0.6] s "
     "until σ reaches the threshold μ = 0.01, then decreases back to K_min; u is held at 1 m/s "
     "while the other linear and angular velocities stay zero."},
    {"Figure 6",
     "§5.2.1, Figure 6 (±15 % parameters and current): the final velocities are almost those of "
     "S1a; K_11 and K_22 rise until σ converges to the sliding mode and settle at values that "
     "cancel the current, with a new equilibrium of thrusts."},
    {"Figure 7",
     "§5.2.1, Figure 7: the trajectories with and without disturbance deviate by about 0.2 m in "
     "the xy plane (the control tracks a velocity, not a position)."},
    {"Figure 8",
     "§5.2.2, Figure 8: a transient at t = 1 s in every panel, linear velocities disturbed for "
     "t ∈ [1, 5] s, steady state by t = 5 s; thrusts settle much as in Figure 6c–d."},
    {"Figure 9",
     "§5.2.2, Figure 9: the xy displacement during the manoeuvre; final position error about "
     "1e-2 m in each direction."},
    {"Figure 10",
     "§5.2.3, Figure 10: the norm of the velocity stays 0.5 m/s for the whole route; the "
     "angular velocity has a transient at each heading change, at each waypoint."},
    {"Figure 11",
     "§5.2.3, Figure 11: the gains adapt all along, especially K_11 and K_22 at the heading "
     "changes; K_33 adapts in the three phases where the dive velocity changes."},
    {"Figure 12", "§5.2.3, Figure 12: the corresponding |σ_i|."},
    {"Figure 13",
     "§5.2.3, Figure 13: ASMC keeps the AUV on the route at constant speed despite the current "
     "of varying direction."},
    {"Figure 14", "§5.2.3, Figure 14: ‖τ‖ differs little between the three controllers."},
    {"Figure 15",
     "§5.2.3, Figure 15: ASMC reduces ‖σ‖ markedly, and its adaptation chatters less than SMC."},
};

/// "Figure 10" from "Figure 10a".
std::string figure_number(const std::string& paper) {
  std::string n = paper;
  if (n.size() > 1 && std::isalpha(static_cast<unsigned char>(n.back())) &&
      std::isdigit(static_cast<unsigned char>(n[n.size() - 2])))
    n.pop_back();
  return n;
}

std::string file_name(const std::string& path) { return fs::path(path).filename().string(); }

/// A relative path inside the report's folder as a URL: anything but [A-Za-z0-9._/-]
/// percent-encoded.
std::string url(const std::string& name) {
  std::string out;
  for (unsigned char c : name) {
    if (std::isalnum(c) || c == '.' || c == '_' || c == '-' || c == '/')
      out += static_cast<char>(c);
    else
      out += fmt::format("%{:02X}", c);
  }
  return out;
}

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

/// The seeds of every scenario, and the parameter draws (one table per distinct draw).
Table seeds_table(const PaperResults& results) {
  Table t;
  t.header = {"scenario", "seed", "current", "current seed", "parameters", "uncertainty seed"};
  std::set<std::string> seen;
  for (const PaperRun& r : results.runs) {
    if (!seen.insert(r.scenario.name).second) continue;
    const Scenario& s = r.scenario;
    t.rows.push_back(
        {s.name, std::to_string(s.seed),
         s.current.enabled ? fmt::format("on from t = {:g} s", s.current.switch_on_time) : "off",
         s.current.enabled ? std::to_string(s.current.seed) : "–",
         s.uncertainty.enabled ? fmt::format("±{:g} %", 100 * s.uncertainty.relative) : "nominal",
         s.uncertainty.enabled ? std::to_string(s.uncertainty.seed) : "–"});
  }
  return t;
}

struct Draw {
  std::vector<std::string> scenarios;
  const std::vector<ParameterDraw>* draw;
};

std::vector<Draw> distinct_draws(const PaperResults& results) {
  std::vector<Draw> draws;
  std::set<std::string> seen;
  for (const std::vector<PaperRun>* list : {&results.runs, &results.other_runs})
    for (const PaperRun& r : *list) {
      if (!r.scenario.uncertainty.enabled) continue;
      const std::string name = r.scenario.name + " (" + reading_label(reading_of(r)) + ")";
      if (!seen.insert(name).second) continue;
      bool merged = false;
      for (Draw& d : draws) {
        bool same = d.draw->size() == r.result.draw.size();
        for (std::size_t i = 0; same && i < r.result.draw.size(); ++i)
          same = (*d.draw)[i].name == r.result.draw[i].name &&
                 (*d.draw)[i].factor == r.result.draw[i].factor;
        if (same) {
          d.scenarios.push_back(name);
          merged = true;
          break;
        }
      }
      if (!merged) draws.push_back({{name}, &r.result.draw});
    }
  return draws;
}

Table draw_table(const Draw& d) {
  Table t;
  t.header = {"parameter", "nominal (controller)", "factor", "plant"};
  for (const ParameterDraw& p : *d.draw)
    if (p.factor != 1.0)
      t.rows.push_back({p.name, fmt::format("{:.6g}", p.nominal), fmt::format("{:g}", p.factor),
                        fmt::format("{:.6g}", p.perturbed)});
  return t;
}

std::string join_names(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i)
    s += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
  return s;
}

std::string markdown_table(const Table& t) {
  auto row = [](const std::vector<std::string>& cells) {
    std::string s;
    for (const std::string& c : cells) {
      std::string escaped;
      for (char ch : c) escaped += ch == '|' ? std::string("\\|") : std::string(1, ch);
      s += "| " + escaped + " ";
    }
    return s + "|\n";
  };
  std::string s = row(t.header);
  for (std::size_t i = 0; i < t.header.size(); ++i) s += "|---";
  s += "|\n";
  for (const auto& r : t.rows) s += row(r);
  return s;
}

std::string html_table(const Table& t) {
  std::string s = "<table>\n<thead><tr>";
  for (const std::string& h : t.header) s += "<th>" + html_escape(h) + "</th>";
  s += "</tr></thead>\n<tbody>\n";
  for (const auto& r : t.rows) {
    s += "<tr>";
    for (const std::string& c : r) s += "<td>" + html_escape(c) + "</td>";
    s += "</tr>\n";
  }
  return s + "</tbody>\n</table>\n";
}

/// Figures grouped by section, in the order they were drawn.
std::vector<std::pair<std::string, std::vector<const Figure*>>> sections(const FigureReport& f) {
  std::vector<std::pair<std::string, std::vector<const Figure*>>> out;
  for (const Figure& fig : f.figures) {
    if (out.empty() || out.back().first != fig.section) out.push_back({fig.section, {}});
    out.back().second.push_back(&fig);
  }
  return out;
}

/// What the paper says about the figures of one section (empty when it shows none of them).
std::vector<std::string> paper_says(const std::vector<const Figure*>& figures) {
  std::vector<std::string> said;
  std::set<std::string> numbers;
  for (const Figure* f : figures) {
    if (f->paper.empty()) continue;
    const std::string n = figure_number(f->paper);
    if (!numbers.insert(n).second) continue;
    if (const auto it = kPaperSays.find(n); it != kPaperSays.end()) said.push_back(it->second);
  }
  return said;
}

std::string figure_label(const Figure& f) {
  return f.paper.empty() ? f.caption : "cf. paper " + f.paper + ": " + f.caption;
}

constexpr const char* kCss = R"(
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; max-width: 1250px;
       margin: 2em auto; padding: 0 1em; color: #222; line-height: 1.45; }
h1 { border-bottom: 2px solid #1f5fbf; padding-bottom: .2em; }
h2 { border-bottom: 1px solid #ccc; padding-bottom: .15em; margin-top: 2em; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.92em; }
th, td { border: 1px solid #bbb; padding: .3em .6em; text-align: left; vertical-align: top; }
th { background: #eef2fa; }
tr:nth-child(even) td { background: #fafafa; }
pre { background: #f4f4f4; padding: .8em; overflow-x: auto; border: 1px solid #ddd; }
code { background: #f4f4f4; padding: 0 .2em; }
.notice { background: #fff4e0; border: 1px solid #e0a040; padding: .6em 1em; }
.paper { color: #444; border-left: 4px solid #1f5fbf; padding-left: .8em; font-style: italic; }
.figures { display: flex; flex-wrap: wrap; gap: 1em; }
figure { margin: 0; flex: 1 1 560px; max-width: 100%; }
figure img { width: 100%; height: auto; border: 1px solid #ddd; }
figcaption { font-size: 0.9em; color: #333; }
details { margin: 1em 0; }
summary { cursor: pointer; font-weight: bold; }
)";

}  // namespace

std::string html_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string markdown_to_html(const std::string& markdown) {
  std::string out;
  const auto append = [](const MD_CHAR* text, MD_SIZE size, void* html) {
    static_cast<std::string*>(html)->append(text, size);
  };
  // CommonMark with GitHub's tables; raw HTML in the text stays text.
  if (md_html(markdown.data(), static_cast<MD_SIZE>(markdown.size()), append, &out,
              MD_FLAG_TABLES | MD_FLAG_NOHTML, 0) != 0)
    throw std::runtime_error("report: md4c could not render the Markdown");
  return out;
}

namespace {

// The report's blocks of figures, in the order a reader asks.
struct FigureBlocks {
  std::vector<std::pair<std::string, std::vector<const Figure*>>> paper;  // Figures 5-15
  std::vector<const Figure*> finding;  // per_parameter: divergence, completion, margin
  std::vector<const Figure*> boxes;    // the campaigns' box plots
  std::vector<std::pair<std::string, std::vector<const Figure*>>> other;  // every run's
};

std::string base_name(const std::string& stem) {
  const auto slash = stem.rfind('/');
  return slash == std::string::npos ? stem : stem.substr(slash + 1);
}

FigureBlocks blocks_of(const FigureReport& figures) {
  FigureBlocks b;
  for (const auto& [section, figs] : sections(figures)) {
    if (section == kPerParameterFindingSection) {
      b.finding.insert(b.finding.end(), figs.begin(), figs.end());
      continue;
    }
    if (!figs.empty() && figs.front()->stem.rfind("campaign/", 0) == 0) {
      for (const Figure* f : figs) {
        const std::string name = base_name(f->stem);
        if (name.rfind("campaign_box_", 0) == 0)
          b.boxes.push_back(f);
        else
          b.finding.push_back(f);
      }
      continue;
    }
    (paper_says(figs).empty() ? b.other : b.paper).emplace_back(section, figs);
  }
  return b;
}

std::string figure_label_of(const Figure& f) {
  return f.stem.rfind("campaign/", 0) == 0 ? f.section + ": " + f.caption : figure_label(f);
}

std::string md_figures(const std::vector<const Figure*>& figs) {
  std::string md;
  for (const Figure* f : figs)
    md += fmt::format("![{0}]({1}.png)\n\n*{0}* ([SVG]({1}.svg))\n\n", figure_label_of(*f),
                      url(f->stem));
  return md;
}

std::string html_figures(const std::vector<const Figure*>& figs) {
  std::string html = "<div class=\"figures\">\n";
  for (const Figure* f : figs)
    html += fmt::format(
        "<figure><a href=\"{0}.svg\"><img src=\"{0}.png\" alt=\"{1}\" loading=\"lazy\"></a>"
        "<figcaption>{1} (<a href=\"{0}.svg\">SVG</a>)</figcaption></figure>\n",
        url(f->stem), html_escape(figure_label_of(*f)));
  return html + "</div>\n";
}

}  // namespace

void write_paper_report(const PaperResults& results, const FigureReport& figures,
                        const std::string& out_dir, const std::string& command) {
  const PaperReportParts parts = paper_report_parts(results);
  const Table seeds = seeds_table(results);
  const std::vector<Draw> draws = distinct_draws(results);
  const FigureBlocks blocks = blocks_of(figures);
  const std::string files_reading = reading_label(results.readings().front());
  const std::string title = "Remora: the paper's section 5 reproduced";
  const std::string intro = fmt::format(
      "remora {} · the adaptive sliding-mode controller (ASMC) of the seed paper against SMC "
      "and CTC-PD on scenarios S1a, S1b, S2 and S3 (equations.md §6). First the paper's claims "
      "checked, "
      "then its figures from runs that complete ({}: the scenario files' reading of the ±15 %), "
      "then the per_parameter reading, where the paper's law diverges. Every file named here is "
      "in this folder; each figure is drawn from the run CSV files by gnuplot (scripts in "
      "runtime/app/plots).",
      REMORA_VERSION, files_reading);
  const std::string no_figures =
      figures.skipped_reason.empty() ? std::string() : "Figures: " + figures.skipped_reason + ".";
  const std::string finding_text = fmt::format(
      "Under the per_parameter reading each parameter of Table 1 gets its own sign. A draw that "
      "lowers the plant's yaw damping N_rr leaves the paper's law (eq. 43) feeding forward more "
      "damping than the plant dissipates, and the yaw rate runs away (docs/closed-loop.md). "
      "Below: the files' seed under that reading, then each campaign's completion rate with its "
      "Wilson 95 % interval ({} draws per_parameter, {} uniform), and each run's outcome against "
      "its damping margin.",
      results.draws, results.uniform_draws);

  // --- report.md ---
  std::string md = "# " + title + "\n\n" + intro + "\n\n";
  if (!no_figures.empty()) md += "> **" + no_figures + "**\n\n";
  md += parts.summary + "\n";
  md += "## Figures 5–15: the paper's experiment (" + files_reading + ")\n\n";
  if (figures.figures.empty()) md += "No figures were drawn.\n\n";
  for (const auto& [section, figs] : blocks.paper) {
    md += "### " + section + "\n\n";
    for (const std::string& said : paper_says(figs)) md += "> The paper, " + said + "\n\n";
    md += md_figures(figs);
  }
  md += "## " + std::string(kPerParameterFindingSection) + "\n\n" + finding_text + "\n\n" +
        md_figures(blocks.finding);
  md += parts.table3 + "\n" + parts.observations + "\n";
  if (!parts.campaign.empty() || !blocks.boxes.empty())
    md += parts.campaign + "\n### Campaign box plots\n\n" + md_figures(blocks.boxes);
  if (!parts.explanations.empty()) md += parts.explanations + "\n";
  md += "## Every run, seeds, draws and data\n\n";
  md += parts.runs + "\n";
  for (const auto& [section, figs] : blocks.other)
    md += "### " + section + "\n\n" + md_figures(figs);
  md += "## Seeds and the parameter draw\n\n" + markdown_table(seeds) + "\n";
  for (const Draw& d : draws)
    md +=
        "Plant parameters of " + join_names(d.scenarios) +
        " (the controller keeps the nominal values; the parameters not listed are unchanged):\n\n" +
        markdown_table(draw_table(d)) + "\n";
  md += "## Data\n\n";
  const auto data_runs = [&](const std::function<void(const PaperRun&)>& each) {
    for (const std::vector<PaperRun>* list : {&results.runs, &results.other_runs})
      for (const PaperRun& r : *list)
        if (!r.result.csv_path.empty()) each(r);
  };
  const auto run_name = [](const PaperRun& r) {
    return fmt::format("{} with {} ({})", r.scenario.name, display_name(r.scenario.controller),
                       r.scenario.uncertainty.enabled ? reading_label(reading_of(r)) : "no draw");
  };
  data_runs([&](const PaperRun& r) {
    md += fmt::format("- {}: [{}]({}), [{}]({})\n", run_name(r), file_name(r.result.csv_path),
                      url(file_name(r.result.csv_path)), file_name(r.result.json_path),
                      url(file_name(r.result.json_path)));
  });
  for (const std::string& f : figures.data_files)
    md += fmt::format("- figure data: [{}]({})\n", file_name(f), url(file_name(f)));
  for (const PaperCampaign& c : results.campaigns)
    if (!c.dir.empty())
      md += fmt::format(
          "- campaign of {}, {} reading: `campaign/{}/{}/` (runs.csv, summary.json, "
          "campaign.json)\n",
          c.scenario, to_string(c.mode), c.scenario, to_string(c.mode));
  md +=
      "- this report: report.md, report.html; `remora paper`'s own summary: [paper.md](paper.md)\n";
  md += "\n## Reproduce\n\n```\n" + command + "\n```\n";

  // --- report.html ---
  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      "<title>" +
      html_escape(title) + "</title>\n<style>" + kCss + "</style>\n</head>\n<body>\n";
  html += "<h1>" + html_escape(title) + "</h1>\n<p>" + html_escape(intro) + "</p>\n";
  if (!no_figures.empty()) html += "<p class=\"notice\">" + html_escape(no_figures) + "</p>\n";
  html += "<section id=\"summary\">\n" + markdown_to_html(parts.summary) + "</section>\n";
  html += "<section id=\"paper-figures\">\n<h2>Figures 5–15: the paper's experiment (" +
          html_escape(files_reading) + ")</h2>\n";
  if (figures.figures.empty()) html += "<p>No figures were drawn.</p>\n";
  for (const auto& [section, figs] : blocks.paper) {
    html += "<h3>" + html_escape(section) + "</h3>\n";
    for (const std::string& said : paper_says(figs))
      html += "<p class=\"paper\">The paper, " + html_escape(said) + "</p>\n";
    html += html_figures(figs);
  }
  html += "</section>\n<section id=\"per-parameter\">\n<h2>" +
          html_escape(kPerParameterFindingSection) + "</h2>\n<p>" + html_escape(finding_text) +
          "</p>\n" + html_figures(blocks.finding) + "</section>\n";
  html += "<section id=\"table3\">\n" + markdown_to_html(parts.table3) +
          markdown_to_html(parts.observations) + "</section>\n";
  if (!parts.campaign.empty() || !blocks.boxes.empty())
    html += "<section id=\"campaigns\">\n" + markdown_to_html(parts.campaign) +
            "<h3>Campaign box plots</h3>\n" + html_figures(blocks.boxes) + "</section>\n";
  if (!parts.explanations.empty())
    html +=
        "<section id=\"explanations\">\n" + markdown_to_html(parts.explanations) + "</section>\n";
  html += "<h2>Every run, seeds, draws and data</h2>\n";
  html += "<details>\n<summary>Every run at the scenario files' seeds</summary>\n" +
          markdown_to_html(parts.runs) + "</details>\n";
  for (const auto& [section, figs] : blocks.other)
    html += "<details>\n<summary>" + html_escape(section) + "</summary>\n" + html_figures(figs) +
            "</details>\n";
  html +=
      "<details>\n<summary>Seeds and the parameter draw</summary>\n<h3>Seeds and the "
      "parameter draw</h3>\n" +
      html_table(seeds);
  for (const Draw& d : draws)
    html += "<p>Plant parameters of " + html_escape(join_names(d.scenarios)) +
            " (the controller keeps the nominal values; the parameters not listed are "
            "unchanged):</p>\n" +
            html_table(draw_table(d));
  html += "</details>\n<details>\n<summary>Data</summary>\n<ul>\n";
  data_runs([&](const PaperRun& r) {
    html += fmt::format(
        "<li>{}: <a href=\"{}\">{}</a>, <a href=\"{}\">{}</a></li>\n", html_escape(run_name(r)),
        url(file_name(r.result.csv_path)), html_escape(file_name(r.result.csv_path)),
        url(file_name(r.result.json_path)), html_escape(file_name(r.result.json_path)));
  });
  for (const std::string& f : figures.data_files)
    html += fmt::format("<li>figure data: <a href=\"{}\">{}</a></li>\n", url(file_name(f)),
                        html_escape(file_name(f)));
  for (const PaperCampaign& c : results.campaigns)
    if (!c.dir.empty())
      html += fmt::format(
          "<li>campaign of {0}, {1} reading: <code>campaign/{0}/{1}/</code> "
          "(runs.csv, summary.json, campaign.json)</li>\n",
          html_escape(c.scenario), to_string(c.mode));
  html +=
      "<li><code>remora paper</code>'s own summary: <a href=\"paper.md\">paper.md</a></li>\n"
      "</ul>\n</details>\n";
  html += "<h2>Reproduce</h2>\n<pre>" + html_escape(command) + "</pre>\n</body>\n</html>\n";

  write_file_atomically(out_dir + "/report.md", md);
  write_file_atomically(out_dir + "/report.html", html);
}

}  // namespace remora
