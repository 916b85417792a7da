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
#include "remora/app/report_templates.h"
#include "remora/app/time_series.h"

#ifndef REMORA_VERSION
#define REMORA_VERSION "unknown"
#endif

namespace remora {

namespace fs = std::filesystem;
namespace mu = kainjow::mustache;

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

// A table row for the report's templates: its cells as they are (for the HTML, which escapes
// them) and with each bar written \| (for the Markdown).
mu::data table_row(const std::vector<std::string>& cells) {
  std::vector<std::string> md;
  for (const std::string& c : cells) {
    std::string escaped;
    for (char ch : c) escaped += ch == '|' ? std::string("\\|") : std::string(1, ch);
    md.push_back(escaped);
  }
  return mu::object{{"cells", template_strings(cells)}, {"md_cells", template_strings(md)}};
}

/// The seeds of every scenario: a row per scenario.
mu::data seeds_rows(const PaperResults& results) {
  std::vector<mu::data> rows;
  std::set<std::string> seen;
  for (const PaperRun& r : results.runs) {
    if (!seen.insert(r.scenario.name).second) continue;
    const Scenario& s = r.scenario;
    rows.push_back(table_row(
        {s.name, std::to_string(s.seed),
         s.current.enabled ? fmt::format("on from t = {:g} s", s.current.switch_on_time) : "off",
         s.current.enabled ? std::to_string(s.current.seed) : "–",
         s.uncertainty.enabled ? fmt::format("±{:g} %", 100 * s.uncertainty.relative) : "nominal",
         s.uncertainty.enabled ? std::to_string(s.uncertainty.seed) : "–"}));
  }
  return template_list(rows);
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

// The parameters a draw changes: a row each.
mu::data draw_rows(const Draw& d) {
  std::vector<mu::data> rows;
  for (const ParameterDraw& p : *d.draw)
    if (p.factor != 1.0)
      rows.push_back(
          table_row({p.name, fmt::format("{:.6g}", p.nominal), fmt::format("{:g}", p.factor),
                     fmt::format("{:.6g}", p.perturbed)}));
  return template_list(rows);
}

std::string join_names(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i)
    s += (i == 0 ? "" : i + 1 == names.size() ? " and " : ", ") + names[i];
  return s;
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

// A block's figures: each its label and its files' stem as a URL.
mu::data figures_data(const std::vector<const Figure*>& figs) {
  std::vector<mu::data> out;
  out.reserve(figs.size());
  for (const Figure* f : figs)
    out.emplace_back(mu::object{{"label", figure_label_of(*f)}, {"url", url(f->stem)}});
  return template_list(out);
}

// Blocks of figures under a heading each: the section, what the paper says of them, the figures.
mu::data blocks_data(
    const std::vector<std::pair<std::string, std::vector<const Figure*>>>& blocks) {
  std::vector<mu::data> out;
  out.reserve(blocks.size());
  for (const auto& block : blocks)
    out.emplace_back(mu::object{{"section", block.first},
                                {"said", template_strings(paper_says(block.second))},
                                {"figures", figures_data(block.second)}});
  return template_list(out);
}

// The data files of the report's last section: every run's CSV and JSON, the figures' data and
// the campaigns' folders.
void add_data_files(const PaperResults& results, const FigureReport& figures, mu::data& data) {
  std::vector<mu::data> runs;
  for (const std::vector<PaperRun>* list : {&results.runs, &results.other_runs})
    for (const PaperRun& r : *list) {
      if (r.result.csv_path.empty()) continue;
      const std::string csv = file_name(r.result.csv_path), json = file_name(r.result.json_path);
      const std::string name =
          fmt::format("{} with {} ({})", r.scenario.name, display_name(r.scenario.controller),
                      r.scenario.uncertainty.enabled ? reading_label(reading_of(r)) : "no draw");
      runs.emplace_back(mu::object{{"name", name},
                                   {"csv", csv},
                                   {"csv_url", url(csv)},
                                   {"json", json},
                                   {"json_url", url(json)}});
    }
  std::vector<mu::data> figure_data;
  figure_data.reserve(figures.data_files.size());
  for (const std::string& f : figures.data_files)
    figure_data.emplace_back(mu::object{{"file", file_name(f)}, {"url", url(file_name(f))}});
  std::vector<mu::data> campaigns;
  for (const PaperCampaign& c : results.campaigns)
    if (!c.dir.empty())
      campaigns.emplace_back(mu::object{{"scenario", c.scenario}, {"mode", to_string(c.mode)}});
  data.set("runs_data", template_list(runs));
  data.set("figure_data", template_list(figure_data));
  data.set("campaigns", template_list(campaigns));
}

// The report's data but for its sections' texts: the headings' values, the figures, the seeds,
// the draws and the files.
mu::data report_data(const PaperResults& results, const FigureReport& figures,
                     const std::string& command) {
  const FigureBlocks blocks = blocks_of(figures);
  const std::string files_reading = reading_label(results.readings().front());
  mu::data data = mu::object{
      {"title", "Remora: the paper's section 5 reproduced"},
      {"intro", render_report_line("report_intro", mu::object{{"version", REMORA_VERSION},
                                                              {"files_reading", files_reading}})},
      {"files_reading", files_reading},
      {"any_figures", !figures.figures.empty()},
      {"paper_blocks", blocks_data(blocks.paper)},
      {"finding_section", kPerParameterFindingSection},
      {"finding_text",
       render_report_line("report_finding",
                          mu::object{{"draws", std::to_string(results.draws)},
                                     {"uniform_draws", std::to_string(results.uniform_draws)}})},
      {"finding", figures_data(blocks.finding)},
      {"boxes", figures_data(blocks.boxes)},
      {"other_blocks", blocks_data(blocks.other)},
      {"seeds", seeds_rows(results)},
      {"command", command}};
  if (!figures.skipped_reason.empty())
    data.set("no_figures", "Figures: " + figures.skipped_reason + ".");
  std::vector<mu::data> draws;
  for (const Draw& d : distinct_draws(results))
    draws.emplace_back(mu::object{{"scenarios", join_names(d.scenarios)}, {"rows", draw_rows(d)}});
  data.set("draws", template_list(draws));
  add_data_files(results, figures, data);
  return data;
}

}  // namespace

void write_paper_report(const PaperResults& results, const FigureReport& figures,
                        const std::string& out_dir, const std::string& command) {
  const PaperReportParts parts = paper_report_parts(results);
  mu::data data = report_data(results, figures, command);
  const bool has_campaign = !parts.campaign.empty() || !blocks_of(figures).boxes.empty();
  data.set("has_campaign", has_campaign);
  data.set("has_explanations", !parts.explanations.empty());
  const auto set_parts = [&](const std::function<std::string(const std::string&)>& form) {
    data.set("summary", form(parts.summary));
    data.set("table3", form(parts.table3));
    data.set("observations", form(parts.observations));
    data.set("campaign", form(parts.campaign));
    data.set("explanations", form(parts.explanations));
    data.set("runs", form(parts.runs));
  };
  set_parts([](const std::string& md) { return md; });
  const std::string md = render_report_template("report_md", data);
  set_parts(markdown_to_html);
  const std::string html = render_report_template("report_html", data, TemplateEscape::html);
  write_file_atomically(out_dir + "/report.md", md);
  write_file_atomically(out_dir + "/report.html", html);
}

}  // namespace remora
