#include "remora/app/figures.h"

#include "remora/app/campaign_figures.h"

#include <fmt/format.h>
#include <fcntl.h>
#include <spawn.h>
#include <csignal>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>
#include <tuple>
#include <utility>

#include "remora/app/time_series.h"

extern char** environ;

namespace remora {

namespace fs = std::filesystem;

namespace {

// The scripts every figure needs besides its own (runtime/app/plots/).
constexpr std::array<const char*, 4> kSharedScripts = {"common.gp", "finish.gp", "columns.gp",
                                                       "runs.gp"};
// At most this many gnuplot processes at a time.
constexpr unsigned kMaxParallel = 8;
// A figure file smaller than this is not a figure (an empty plot is already a few kB).
constexpr std::uintmax_t kMinFigureBytes = 512;

const char* display_name(const std::string& controller) {
  return display_name(controller_kind_from_string(controller));
}

/// A gnuplot string literal: single quotes, a quote inside doubled.
std::string gnuplot_string(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += '\'';
    out += c;
  }
  return out + "'";
}

using Job = GnuplotFigure;

std::string assignments(const Job& job, const std::string& plots_dir, const std::string& out) {
  std::string s = "plots=" + gnuplot_string(plots_dir) + "; out=" + gnuplot_string(out);
  for (const auto& [name, value] : job.strings) s += "; " + name + "=" + gnuplot_string(value);
  for (const auto& [name, value] : job.numbers) s += fmt::format("; {}={:.17g}", name, value);
  return s;
}

/// The note added to a title when a run did not go the whole way.
std::string outcome_note(const RunResult& r) {
  if (!r.completed) return fmt::format(" · diverged at t = {:.3g} s", r.end_time);
  return {};
}

std::string run_title(const RunResult& r, const std::string& what) {
  return fmt::format("{} · {} · seed {} — {}{}", r.scenario, display_name(r.controller), r.seed,
                     what, outcome_note(r));
}

/// Thrusters split into horizontal and vertical by the z component of their body direction
/// (the vehicle's `<name>_d_z` parameter, as recorded in the run's parameter draw); a thruster
/// whose direction is not recorded counts as horizontal.
std::pair<std::vector<std::string>, std::vector<std::string>> thruster_groups(const RunResult& r) {
  std::vector<std::string> horizontal, vertical;
  for (const std::string& name : r.thruster_names) {
    double d_z = 0.0;
    for (const ParameterDraw& p : r.draw)
      if (p.name == name + "_d_z") d_z = p.nominal;
    (std::abs(d_z) >= 0.5 ? vertical : horizontal).push_back(name);
  }
  return {horizontal, vertical};
}

std::string joined(const std::vector<std::string>& words, const std::string& prefix = "") {
  std::string s;
  for (const std::string& w : words) s += (s.empty() ? "" : " ") + prefix + w;
  return s;
}

/// The paper's figure for one per-run figure kind of a scenario (ASMC runs only).
std::string paper_figure(const std::string& scenario, const std::string& kind) {
  static const std::map<std::string, std::map<std::string, std::string>> figures = {
      {"S1a",
       {{"velocity_linear", "Figure 5a"},
        {"gains", "Figure 5b"},
        {"thrusts_horizontal", "Figure 5c"},
        {"thrusts_vertical", "Figure 5c"},
        {"sigma", "Figure 5d"}}},
      {"S1b",
       {{"velocity_linear", "Figure 6a"},
        {"velocity_angular", "Figure 6b"},
        {"thrusts_horizontal", "Figure 6c"},
        {"thrusts_vertical", "Figure 6d"},
        {"gains", "Figure 6e"},
        {"sigma", "Figure 6f"}}},
      {"S2",
       {{"velocity_linear", "Figure 8a"},
        {"velocity_angular", "Figure 8b"},
        {"thrusts_horizontal", "Figure 8c"},
        {"thrusts_vertical", "Figure 8d"},
        {"gains", "Figure 8e"},
        {"sigma", "Figure 8f"}}},
      {"S3",
       {{"velocity_linear", "Figure 10a"},
        {"velocity_angular", "Figure 10b"},
        {"thrusts_horizontal", "Figure 10c"},
        {"thrusts_vertical", "Figure 10d"},
        {"gains", "Figure 11"},
        {"sigma", "Figure 12"}}}};
  const auto s = figures.find(scenario);
  if (s == figures.end()) return {};
  const auto k = s->second.find(kind);
  return k == s->second.end() ? std::string() : k->second;
}

std::string section_of(const Scenario& s, const RunResult& r) {
  return fmt::format("{} with {} — {}", s.name, display_name(r.controller), s.description);
}

/// The six figures of one run, from its CSV file.
std::vector<Job> run_jobs(const RunResult& r, const Scenario& s, bool paper_numbers) {
  std::vector<Job> jobs;
  if (r.csv_path.empty()) return jobs;
  const std::string stem = s.name + "_" + r.controller + "_";
  const std::string section = section_of(s, r);
  auto add = [&](const std::string& kind, const std::string& script, const std::string& what,
                 const std::string& caption) {
    Job job;
    job.figure.stem = stem + kind;
    job.figure.section = section;
    job.figure.caption = caption;
    if (paper_numbers && r.controller == "asmc") job.figure.paper = paper_figure(s.name, kind);
    job.script = script;
    job.strings = {{"figtitle", run_title(r, what)}, {"datafile", r.csv_path}};
    jobs.push_back(std::move(job));
    return &jobs.back();
  };
  add("velocity_linear", "velocity_linear.gp", "body linear velocities",
      "Body-frame linear velocities u, v, w and their commands (dashed).");
  add("velocity_angular", "velocity_angular.gp", "body angular velocities",
      "Body-frame angular velocities p, q, r and their commands (dashed).");
  const auto [horizontal, vertical] = thruster_groups(r);
  for (const auto& [group, names] : {std::pair{std::string("horizontal"), horizontal},
                                     std::pair{std::string("vertical"), vertical}}) {
    if (names.empty()) continue;
    Job* job = add("thrusts_" + group, "thrusts.gp", group + " thrusts",
                   fmt::format("Thrusts of the {} thrusters {}.", group, fmt::join(names, ", ")));
    job->strings.emplace_back("thrusters", joined(names));
    job->strings.emplace_back("group", group);
  }
  const SlidingModeGains& gains = s.gains();
  Job* k = add("gains", "gains.gp", gains.adaptive ? "adaptive gains K" : "gains K (fixed)",
               gains.adaptive ? "Adaptive gains K_ii (eq. 47), with the floor K_min."
                              : "Gains K_ii: fixed for this controller (eqs. 80–81).");
  k->numbers = {{"adaptive", gains.adaptive ? 1.0 : 0.0}, {"K_min", gains.K_min}};
  Job* sigma = add("sigma", "sigma.gp", "|σ_i| (log scale)",
                   "Absolute value of each sliding variable σ_i on a log axis, with the "
                   "threshold μ; exact zeros have no point on a log axis.");
  sigma->numbers = {{"mu", gains.mu}};
  return jobs;
}

/// Beside a run's own figures: the current it met (when there is one) and, on a route, its
/// heading against the LOS heading.
std::vector<Job> disturbance_jobs(const RunResult& r, const Scenario& s) {
  std::vector<Job> jobs;
  if (r.csv_path.empty()) return jobs;
  const std::string stem = s.name + "_" + r.controller + "_";
  if (s.current.enabled) {
    Job job;
    job.figure = {stem + "current", section_of(s, r),
                  "The water current the run met (eq. 30): its speed |v_c| and its direction in "
                  "the horizontal plane; the same for every controller at this seed.",
                  ""};
    job.script = "current.gp";
    job.strings = {{"figtitle", run_title(r, "water current")}, {"datafile", r.csv_path}};
    jobs.push_back(std::move(job));
  }
  if (s.route) {
    Job job;
    job.figure = {stem + "heading", section_of(s, r),
                  "Heading ψ against the LOS heading ψ + e_ψ (e_ψ = r_d / K_ψ, eqs. 76–79), with "
                  "the active waypoint.",
                  ""};
    job.script = "heading.gp";
    job.strings = {{"figtitle", run_title(r, "heading and LOS heading")}, {"datafile", r.csv_path}};
    job.numbers = {{"yaw_gain", s.route->los.yaw_gain}};
    jobs.push_back(std::move(job));
  }
  return jobs;
}

/// Several runs on one figure: file1..file<n>, title1..title<n>.
void add_runs(Job& job, const std::vector<std::pair<const RunResult*, std::string>>& runs) {
  job.numbers.emplace_back("n", static_cast<double>(runs.size()));
  for (std::size_t i = 0; i < runs.size(); ++i) {
    job.strings.emplace_back(fmt::format("file{}", i + 1), runs[i].first->csv_path);
    job.strings.emplace_back(fmt::format("title{}", i + 1), runs[i].second);
  }
}

/// A run's line in a legend: its name and, when it stopped early, where.
std::string legend(const RunResult& r, const std::string& name) {
  return r.completed ? name : fmt::format("{} (diverged at {:.3g} s)", name, r.end_time);
}

std::string route_note(const RunResult& r, const Scenario& s) {
  if (!s.route) return {};
  return r.route_finished ? " · route finished"
                          : fmt::format(" · route not finished, {:.3g} m from the last waypoint",
                                        r.distance_to_last_waypoint);
}

/// The route's waypoints as CSV (x,y,z,V), next to the figures that draw them; into `output`
/// when given. Returns the path to read them from now (the temporary, with `output`).
std::string write_waypoints(const Scenario& s, const Route& route, const std::string& out_dir,
                            OutputTransaction* output = nullptr) {
  std::string text = fmt::format(
      "# {} route ({}): waypoint positions, NED world frame [m], and speeds [m/s]\nx,y,z,V\n",
      s.name, s.file.empty() ? std::string("built in") : fs::path(s.file).filename().string());
  for (const Waypoint& w : route.waypoints)
    text += fmt::format("{:.17g},{:.17g},{:.17g},{:.17g}\n", w.position_w.x(), w.position_w.y(),
                        w.position_w.z(), w.speed);
  const std::string name = s.name + "_waypoints.dat";
  if (output) {
    output->write(name, text);
    return output->temporary(name);
  }
  std::string path = out_dir + "/" + name;
  write_file_atomically(path, text);
  return path;
}

bool file_starts_with(const std::string& path, const std::string& prefix) {
  std::ifstream in(path, std::ios::binary);
  std::string head(prefix.size(), '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  return in && head == prefix;
}

bool svg_complete(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  const std::string text = os.str();
  return (text.rfind("<?xml", 0) == 0 || text.rfind("<svg", 0) == 0) &&
         text.find("</svg>") != std::string::npos;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// What went wrong with one figure, or "" when its two files are good.
std::string check_figure(const std::string& svg, const std::string& png) {
  std::error_code ec;
  for (const std::string& f : {svg, png})
    if (!fs::exists(f) || fs::file_size(f, ec) < kMinFigureBytes)
      return fmt::format("{} missing or too small", fs::path(f).filename().string());
  if (!file_starts_with(png, "\x89PNG\r\n\x1a\n")) return "the PNG file has no PNG signature";
  if (!svg_complete(svg)) return "the SVG file is incomplete";
  return {};
}

struct Running {
  pid_t pid;
  std::size_t job;
  std::chrono::steady_clock::time_point start;
};

/// How long one gnuplot may run before it is killed: REMORA_GNUPLOT_TIMEOUT seconds (a positive
/// number), default kDefaultGnuplotTimeout.
double gnuplot_timeout_seconds() {
  const char* text = std::getenv("REMORA_GNUPLOT_TIMEOUT");
  if (text == nullptr || *text == '\0') return kDefaultGnuplotTimeout;
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  return (end != text && *end == '\0' && v > 0 && std::isfinite(v)) ? v : kDefaultGnuplotTimeout;
}

/// Starts gnuplot for one job, its standard output and error into `log`.
pid_t spawn_gnuplot(const std::string& gnuplot, const std::string& script, const std::string& vars,
                    const std::string& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<std::string> args = {gnuplot, "-e", vars, script};
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  // Its own process group, so that a hung one is killed with everything it started.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, gnuplot.c_str(), &actions, &attributes, argv.data(), environ);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

/// Runs the jobs with gnuplot, a few at a time. Each figure is drawn under a temporary name,
/// checked (PNG signature, complete SVG) and renamed into place; a failed figure leaves no file.
FigureReport run_jobs_with_gnuplot(const std::vector<Job>& jobs, const std::string& out_dir,
                                   const std::string& plots_dir, const FigureProgress& progress,
                                   std::vector<std::string> data_files,
                                   OutputTransaction* output = nullptr) {
  FigureReport report;
  report.data_files = std::move(data_files);
  // A figure file of this run's: into the transaction, or renamed into place now.
  auto remove_figure = [&](const std::string& name) {
    std::error_code ec;
    if (output)
      output->remove_at_commit(name);
    else
      fs::remove(out_dir + "/" + name, ec);
  };
  // Figures left from an earlier run would show another run's data: none survive a skip.
  auto remove_stale = [&] {
    for (const Job& job : jobs)
      for (const char* ext : {".svg", ".png"}) remove_figure(job.figure.stem + ext);
  };
  const std::string gnuplot = find_on_path("gnuplot");
  if (gnuplot.empty()) {
    remove_stale();
    report.skipped_reason =
        fmt::format("gnuplot not found on PATH: figures skipped; the CSV data is in {}", out_dir);
    return report;
  }
  std::vector<std::string> scripts(kSharedScripts.begin(), kSharedScripts.end());
  for (const Job& job : jobs) scripts.push_back(job.script);
  for (const std::string& s : scripts)
    if (!fs::is_regular_file(fs::path(plots_dir) / s)) {
      remove_stale();
      report.skipped_reason =
          fmt::format("gnuplot script {} not found in {}: figures skipped; the CSV data is in {}",
                      s, plots_dir, out_dir);
      return report;
    }

  std::vector<std::string> failures(jobs.size());
  // Each job draws into <base>.svg and <base>.png, base a unique temporary of the folder.
  std::vector<std::string> bases(jobs.size());
  std::vector<bool> timed_out(jobs.size(), false);
  const double timeout = gnuplot_timeout_seconds();
  auto temporary = [&](std::size_t i) {
    if (bases[i].empty()) bases[i] = make_temporary(out_dir);
    return bases[i];
  };
  auto finish = [&](std::size_t i, int status) {
    const std::string tmp = temporary(i), svg = tmp + ".svg", png = tmp + ".png",
                      log = tmp + ".log";
    const std::string final_stem = out_dir + "/" + jobs[i].figure.stem;
    std::error_code ec;
    std::string problem;
    if (timed_out[i]) {
      problem = fmt::format(
          "gnuplot did not finish within {:g} s and was killed "
          "(REMORA_GNUPLOT_TIMEOUT sets the limit)",
          timeout);
    } else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::string message = read_text(log);
      while (!message.empty() && (message.back() == '\n' || message.back() == ' '))
        message.pop_back();
      const auto last_line = message.rfind('\n');
      problem =
          fmt::format("gnuplot {} ({})",
                      WIFEXITED(status) ? fmt::format("exited with status {}", WEXITSTATUS(status))
                                        : std::string("was killed"),
                      last_line == std::string::npos ? message : message.substr(last_line + 1));
    } else {
      problem = check_figure(svg, png);
    }
    if (problem.empty()) {
      if (output) {
        output->adopt(svg, jobs[i].figure.stem + ".svg");
        output->adopt(png, jobs[i].figure.stem + ".png");
      } else {
        fs::rename(svg, final_stem + ".svg", ec);
        if (!ec) fs::rename(png, final_stem + ".png", ec);
        if (ec) problem = "cannot rename into place: " + ec.message();
      }
    }
    if (!problem.empty()) {
      failures[i] = jobs[i].figure.stem + ": " + problem;
      for (const std::string& f : {svg, png}) fs::remove(f, ec);  // no half-written figure
      for (const char* ext : {".svg", ".png"}) remove_figure(jobs[i].figure.stem + ext);
    }
    fs::remove(log, ec);
    fs::remove(tmp, ec);
  };

  const unsigned parallel = std::clamp(std::thread::hardware_concurrency(), 1u, kMaxParallel);
  std::vector<Running> running;
  std::size_t next = 0, finished = 0;
  if (progress) progress("figures", 0.0);
  while (finished < jobs.size()) {
    while (next < jobs.size() && running.size() < parallel) {
      const std::string tmp = temporary(next);
      const pid_t pid = spawn_gnuplot(gnuplot, (fs::path(plots_dir) / jobs[next].script).string(),
                                      assignments(jobs[next], plots_dir, tmp), tmp + ".log");
      if (pid < 0) {
        finish(next, -1);
        failures[next] = jobs[next].figure.stem + ": cannot start " + gnuplot;
        ++finished;
      } else {
        running.push_back({pid, next, std::chrono::steady_clock::now()});
      }
      ++next;
    }
    if (running.empty()) continue;
    // Wait for any of them, a bounded time: a hung gnuplot is killed (its process group).
    bool any = false;
    for (std::size_t k = 0; k < running.size();) {
      const Running r = running[k];
      int status = 0;
      pid_t done = waitpid(r.pid, &status, WNOHANG);
      if (done == 0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - r.start).count() >
              timeout) {
        ::kill(-r.pid, SIGKILL);
        ::kill(r.pid, SIGKILL);
        done = waitpid(r.pid, &status, 0);
        timed_out[r.job] = true;
      }
      if (done == 0) {
        ++k;
        continue;
      }
      if (done < 0) status = -1;
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
      finish(r.job, status);
      ++finished;
      any = true;
      if (progress)
        progress("figures", static_cast<double>(finished) / static_cast<double>(jobs.size()));
    }
    if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  std::vector<std::string> problems;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (!failures[i].empty()) {
      problems.push_back(failures[i]);
      continue;
    }
    report.figures.push_back(jobs[i].figure);
    for (const char* ext : {".svg", ".png"})
      report.files.push_back(out_dir + "/" + jobs[i].figure.stem + ext);
  }
  report.made = problems.empty();
  if (!problems.empty())
    report.skipped_reason = fmt::format("{} of {} figures failed: {}", problems.size(), jobs.size(),
                                        fmt::join(problems, "; "));
  return report;
}

}  // namespace

std::string find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return {};
  std::stringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) dir = ".";
    const fs::path candidate = fs::path(dir) / program;
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0)
      return fs::absolute(candidate, ec).string();
  }
  return {};
}

FigureReport draw_with_gnuplot(const std::vector<GnuplotFigure>& figures,
                               const std::string& out_dir, const std::string& plots_dir,
                               const FigureProgress& progress,
                               std::vector<std::string> data_files) {
  return run_jobs_with_gnuplot(figures, out_dir, plots_dir, progress, std::move(data_files));
}

FigureReport make_paper_figures(const PaperResults& results, const std::string& out_dir,
                                const std::string& plots_dir, const FigureProgress& progress) {
  std::vector<Job> jobs;
  std::vector<std::string> data_files;
  // Per run, the paper's order: S1a, S1b, S2, S3, ASMC first (the paper shows only ASMC); beside
  // ASMC's, the current it met and, on a route, its heading against the LOS heading.
  for (ControllerKind kind : kControllerKinds)
    for (const PaperRun& run : results.runs)
      if (run.scenario.controller == kind) {
        for (Job& job : run_jobs(run.result, run.scenario, true)) jobs.push_back(std::move(job));
        if (kind != ControllerKind::asmc || run.result.csv_path.empty()) continue;
        for (Job& job : disturbance_jobs(run.result, run.scenario)) jobs.push_back(std::move(job));
      }

  auto find = [&](const std::string& name, ControllerKind kind) -> const PaperRun* {
    for (const PaperRun& r : results.runs)
      if (r.scenario.name == name && r.scenario.controller == kind && !r.result.csv_path.empty())
        return &r;
    return nullptr;
  };
  const std::array<ControllerKind, 3>& controllers = kControllerKinds;
  auto all_controllers = [&](const std::string& name) {
    std::vector<std::pair<const RunResult*, std::string>> runs;
    for (ControllerKind kind : controllers)
      if (const PaperRun* r = find(name, kind))
        runs.emplace_back(&r->result, legend(r->result, display_name(kind)));
    return runs;
  };

  // Figure 7: S1a and S1b (ASMC) in 3-D.
  const PaperRun* s1a = find("S1a", ControllerKind::asmc);
  const PaperRun* s1b = find("S1b", ControllerKind::asmc);
  if (s1a && s1b) {
    Job job;
    job.figure = {
        "S1_asmc_trajectory_3d", "S1a and S1b — surge 1 m/s without and with disturbances",
        "3-D trajectories of S1a (nominal) and S1b (±15 % parameters, current), ASMC.", "Figure 7"};
    job.script = "trajectory_3d.gp";
    job.strings = {{"figtitle", fmt::format("S1a and S1b · ASMC · seed {} / {} — 3-D trajectory",
                                            s1a->result.seed, s1b->result.seed)},
                   {"waypoints", ""}};
    add_runs(job, {{&s1a->result, legend(s1a->result, "S1a (nominal, no current)")},
                   {&s1b->result, legend(s1b->result, "S1b (±15 %, current)")}});
    jobs.push_back(std::move(job));
  }
  // Figure 9: S2 in the horizontal plane, the three controllers (the paper shows ASMC).
  if (const auto runs = all_controllers("S2"); !runs.empty()) {
    Job job;
    job.figure = {"S2_trajectory_xy", "S2 — hold position, current switched on at t = 1 s",
                  "Horizontal-plane trajectories of S2 for the three controllers (the paper shows "
                  "ASMC only).",
                  "Figure 9"};
    job.script = "trajectory_xy.gp";
    job.strings = {{"figtitle", fmt::format("S2 · ASMC, SMC, CTC-PD · seed {} — xy trajectory",
                                            runs.front().first->seed)},
                   {"waypoints", ""}};
    add_runs(job, runs);
    jobs.push_back(std::move(job));
  }
  // Figures 13–15: S3, the three controllers.
  if (const auto runs = all_controllers("S3"); !runs.empty()) {
    const PaperRun* first = nullptr;
    for (ControllerKind kind : controllers)
      if (first == nullptr) first = find("S3", kind);
    const std::string section = "S3 — path following, the three controllers";
    const std::uint64_t seed = runs.front().first->seed;
    std::string waypoints;
    if (first != nullptr && first->scenario.route) {
      waypoints = write_waypoints(first->scenario, *first->scenario.route, out_dir);
      data_files.push_back(waypoints);
    }
    Job trajectory;
    trajectory.figure = {"S3_trajectory_3d", section,
                         "3-D trajectories of S3 for the three controllers, with the route's "
                         "waypoints (dashed).",
                         "Figure 13"};
    trajectory.script = "trajectory_3d.gp";
    trajectory.strings = {{"figtitle", fmt::format("S3 · ASMC, SMC, CTC-PD · seed {} — 3-D "
                                                   "trajectory and waypoints",
                                                   seed)},
                          {"waypoints", waypoints}};
    std::vector<std::pair<const RunResult*, std::string>> routed;
    routed.reserve(runs.size());
    for (const auto& [r, name] : runs)
      routed.emplace_back(r, r->completed && !r->route_finished
                                 ? name + fmt::format(" (route not finished, {:.3g} m to go)",
                                                      r->distance_to_last_waypoint)
                                 : name);
    add_runs(trajectory, routed);
    jobs.push_back(std::move(trajectory));

    Job from_above;
    from_above.figure = {"S3_route_xy", section,
                         "S3's route from above for the three controllers: the waypoints, and "
                         "the LOS sphere of radius R around each, where the guidance switches to "
                         "the next segment.",
                         ""};
    from_above.script = "trajectory_xy.gp";
    from_above.strings = {{"figtitle", fmt::format("S3 · ASMC, SMC, CTC-PD · seed {} — the route "
                                                   "from above",
                                                   seed)},
                          {"waypoints", waypoints}};
    from_above.numbers = {{"radius", first != nullptr && first->scenario.route
                                         ? first->scenario.route->los.radius
                                         : 0.0}};
    add_runs(from_above, routed);
    jobs.push_back(std::move(from_above));

    const auto [horizontal, vertical] = thruster_groups(*runs.front().first);
    std::vector<std::string> thrusters = horizontal;
    thrusters.insert(thrusters.end(), vertical.begin(), vertical.end());
    Job tau;
    tau.figure = {"S3_tau_norm", section,
                  "Norm of the control signal ‖τ‖ (all thrusts) for the three controllers.",
                  "Figure 14"};
    tau.script = "norm_compare.gp";
    tau.strings = {{"figtitle", fmt::format("S3 · ASMC, SMC, CTC-PD · seed {} — ‖τ‖", seed)},
                   {"normcols", joined(thrusters, "tau_")},
                   {"ylabeltext", "‖τ‖ (2-norm of the thrusts) [N]"}};
    tau.numbers = {{"logy", 0.0}};
    add_runs(tau, runs);
    jobs.push_back(std::move(tau));

    Job sigma;
    sigma.figure = {"S3_sigma_norm", section,
                    "Norm of the sliding variable ‖σ‖ for the three controllers, log axis.",
                    "Figure 15"};
    sigma.script = "norm_compare.gp";
    sigma.strings = {{"figtitle", fmt::format("S3 · ASMC, SMC, CTC-PD · seed {} — ‖σ‖", seed)},
                     {"normcols", "sigma_1 sigma_2 sigma_3 sigma_4 sigma_5 sigma_6"},
                     {"ylabeltext", "‖σ‖ (2-norm; m/s and rad/s components)"}};
    sigma.numbers = {{"logy", 1.0}};
    add_runs(sigma, runs);
    jobs.push_back(std::move(sigma));
  }
  // The per_parameter finding: S1b with ASMC at the files' seed, each parameter its own sign.
  for (const PaperRun& r : results.other_runs)
    if (r.scenario.name == "S1b" && r.scenario.controller == ControllerKind::asmc &&
        r.scenario.uncertainty.mode == UncertaintyParams::Mode::per_parameter)
      for (Job& job : run_jobs(r.result, r.scenario, false))
        if (job.figure.stem == "S1b_asmc_velocity_angular") {
          job.figure.stem = "S1b_asmc_per_parameter_velocity_angular";
          for (auto& [name, value] : job.strings)
            if (name == "figtitle") value = "per_parameter reading · " + value;
          job.figure.section = kPerParameterFindingSection;
          job.figure.caption = fmt::format(
              "S1b with ASMC at the files' seed {} in the per_parameter reading: body angular "
              "velocities; {}.",
              r.result.seed,
              r.result.completed ? std::string("the run completes")
                                 : fmt::format("the yaw rate runs away and the run stops at "
                                               "t = {:.3g} s",
                                               r.result.end_time));
          jobs.push_back(std::move(job));
        }
  FigureReport report =
      run_jobs_with_gnuplot(jobs, out_dir, plots_dir, progress, std::move(data_files));
  // The campaigns' own figures (`remora campaign --plot`), in their folders.
  for (const PaperCampaign& c : results.campaigns) {
    if (c.dir.empty()) continue;
    const FigureReport drawn = make_campaign_figures(c.dir, plots_dir, progress);
    const std::string prefix = fs::path(c.dir).lexically_relative(out_dir).generic_string() + "/";
    for (Figure f : drawn.figures) {
      f.stem = prefix + f.stem;
      f.section = fmt::format(
          "Campaign of {}, {} reading ({} draws)", c.scenario, to_string(c.mode),
          c.mode == UncertaintyParams::Mode::uniform ? results.uniform_draws : results.draws);
      report.figures.push_back(std::move(f));
    }
    report.files.insert(report.files.end(), drawn.files.begin(), drawn.files.end());
    report.made = report.made && drawn.made;
    if (report.skipped_reason.empty()) report.skipped_reason = drawn.skipped_reason;
  }
  return report;
}

FigureReport make_run_figures(const RunResult& result, const Scenario& scenario,
                              const std::string& out_dir, const std::string& plots_dir,
                              const FigureProgress& progress, OutputTransaction* output) {
  std::vector<Job> jobs = run_jobs(result, scenario, false);
  std::vector<std::string> data_files;
  if (!result.csv_path.empty()) {
    std::string waypoints;
    if (scenario.route) {
      waypoints = write_waypoints(scenario, *scenario.route, out_dir, output);
      data_files.push_back(out_dir + "/" + scenario.name + "_waypoints.dat");
    }
    const std::string stem = scenario.name + "_" + result.controller + "_";
    const std::string section = section_of(scenario, result);
    const std::string name = display_name(result.controller);
    const std::string route = scenario.route ? ", with the route's waypoints." : ".";
    for (const auto& [kind, script, what, caption] :
         {std::tuple{"trajectory_3d", "trajectory_3d.gp", "3-D trajectory", "3-D trajectory"},
          std::tuple{"trajectory_xy", "trajectory_xy.gp", "xy trajectory",
                     "Horizontal-plane trajectory"}}) {
      Job job;
      job.figure = {stem + kind, section, caption + route, ""};
      job.script = script;
      job.strings = {{"figtitle", run_title(result, what) + route_note(result, scenario)},
                     {"waypoints", waypoints}};
      add_runs(job, {{&result, legend(result, name)}});
      jobs.push_back(std::move(job));
    }
  }
  return run_jobs_with_gnuplot(jobs, out_dir, plots_dir, progress, std::move(data_files), output);
}

}  // namespace remora
