#include "remora/app/figures.h"

#include "remora/app/campaign_figures.h"

#include <csignal>
#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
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
                  "The water current the run met (eq. 30): its speed |v_c| and its "
                  "direction in "
                  "the horizontal plane; the same for every controller at this seed.",
                  ""};
    job.script = "current.gp";
    job.strings = {{"figtitle", run_title(r, "water current")}, {"datafile", r.csv_path}};
    jobs.push_back(std::move(job));
  }
  if (s.route) {
    Job job;
    job.figure = {stem + "heading", section_of(s, r),
                  "Heading ψ against the LOS heading ψ + e_ψ (e_ψ = r_d / K_ψ, "
                  "eqs. 76–79), with "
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
      "# {} route ({}): waypoint positions, NED world frame [m], "
      "and speeds [m/s]\nx,y,z,V\n",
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

/// Why the figures cannot be drawn at all: no gnuplot on PATH, or a script missing from `plots_dir`
/// (the shared ones, then each job's); "" when they can.
std::string missing_tools(const std::vector<Job>& jobs, const std::string& gnuplot,
                          const std::string& plots_dir, const std::string& out_dir) {
  if (gnuplot.empty())
    return fmt::format("gnuplot not found on PATH: figures skipped; the CSV data is in {}",
                       out_dir);
  std::vector<std::string> scripts(kSharedScripts.begin(), kSharedScripts.end());
  for (const Job& job : jobs) scripts.push_back(job.script);
  for (const std::string& s : scripts)
    if (!fs::is_regular_file(fs::path(plots_dir) / s))
      return fmt::format(
          "gnuplot script {} not found in {}: figures skipped; "
          "the CSV data is in {}",
          s, plots_dir, out_dir);
  return {};
}

/// A gnuplot that failed, from its exit status and its output `log`: how it ended, and the last
/// line it wrote.
std::string gnuplot_failure(int status, std::string log) {
  while (!log.empty() && (log.back() == '\n' || log.back() == ' ')) log.pop_back();
  const auto last_line = log.rfind('\n');
  return fmt::format("gnuplot {} ({})",
                     WIFEXITED(status) ? fmt::format("exited with status {}", WEXITSTATUS(status))
                                       : std::string("was killed"),
                     last_line == std::string::npos ? log : log.substr(last_line + 1));
}

/// The jobs of one draw_with_gnuplot: each draws under a temporary base of the folder, is checked
/// when its gnuplot ends and moved into place, or leaves no file and a failure.
class GnuplotBatch {
 public:
  GnuplotBatch(const std::vector<Job>& jobs, const std::string& out_dir, OutputTransaction* output)
      : jobs_(jobs),
        out_dir_(out_dir),
        output_(output),
        failures_(jobs.size()),
        bases_(jobs.size()),
        timed_out_(jobs.size(), false),
        timeout_(gnuplot_timeout_seconds()) {}

  /// Figures left from an earlier run would show another run's data: none survive a skip.
  void remove_stale() {
    for (const Job& job : jobs_)
      for (const char* ext : {".svg", ".png"}) remove_figure(job.figure.stem + ext);
  }

  /// Runs every job, at most `parallel` gnuplot processes at a time.
  void run(const std::string& gnuplot, const std::string& plots_dir,
           const FigureProgress& progress) {
    const unsigned parallel = std::clamp(std::thread::hardware_concurrency(), 1u, kMaxParallel);
    std::vector<Running> running;
    std::size_t next = 0, finished = 0;
    if (progress) progress("figures", 0.0);
    while (finished < jobs_.size()) {
      for (; next < jobs_.size() && running.size() < parallel; ++next)
        if (!start(next, gnuplot, plots_dir, running)) ++finished;
      if (running.empty()) continue;
      if (!reap(running, finished, progress))
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  /// The figures drawn, their files, and what went wrong with the others.
  void collect(FigureReport& report) const {
    std::vector<std::string> problems;
    for (std::size_t i = 0; i < jobs_.size(); ++i) {
      if (!failures_[i].empty()) {
        problems.push_back(failures_[i]);
        continue;
      }
      report.figures.push_back(jobs_[i].figure);
      for (const char* ext : {".svg", ".png"})
        report.files.push_back(out_dir_ + "/" + jobs_[i].figure.stem + ext);
    }
    report.made = problems.empty();
    if (!problems.empty())
      report.skipped_reason = fmt::format("{} of {} figures failed: {}", problems.size(),
                                          jobs_.size(), fmt::join(problems, "; "));
  }

 private:
  /// A figure file of this run's: into the transaction, or removed from the folder now.
  void remove_figure(const std::string& name) {
    std::error_code ec;
    if (output_)
      output_->remove_at_commit(name);
    else
      fs::remove(out_dir_ + "/" + name, ec);
  }

  /// Job i draws into <base>.svg and <base>.png, base a unique temporary of the folder.
  const std::string& temporary(std::size_t i) {
    if (bases_[i].empty()) bases_[i] = make_temporary(out_dir_);
    return bases_[i];
  }

  /// Starts gnuplot for job i; a job that cannot start is finished as failed (false).
  bool start(std::size_t i, const std::string& gnuplot, const std::string& plots_dir,
             std::vector<Running>& running) {
    const std::string tmp = temporary(i);
    const pid_t pid = spawn_gnuplot(gnuplot, (fs::path(plots_dir) / jobs_[i].script).string(),
                                    assignments(jobs_[i], plots_dir, tmp), tmp + ".log");
    if (pid < 0) {
      finish(i, -1);
      failures_[i] = jobs_[i].figure.stem + ": cannot start " + gnuplot;
      return false;
    }
    running.push_back({pid, i, std::chrono::steady_clock::now()});
    return true;
  }

  /// waitpid without blocking: 0 while it runs; past the timeout its process group is killed.
  pid_t wait_or_kill(const Running& r, int& status) {
    pid_t done = waitpid(r.pid, &status, WNOHANG);
    if (done == 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - r.start).count() >
            timeout_) {
      ::kill(-r.pid, SIGKILL);
      ::kill(r.pid, SIGKILL);
      done = waitpid(r.pid, &status, 0);
      timed_out_[r.job] = true;
    }
    return done;
  }

  /// Finishes the jobs whose gnuplot has ended (or was killed); false when none has.
  bool reap(std::vector<Running>& running, std::size_t& finished, const FigureProgress& progress) {
    bool any = false;
    for (std::size_t k = 0; k < running.size();) {
      const Running r = running[k];
      int status = 0;
      const pid_t done = wait_or_kill(r, status);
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
        progress("figures", static_cast<double>(finished) / static_cast<double>(jobs_.size()));
    }
    return any;
  }

  /// What went wrong with job i, its gnuplot ended with `status`; "" when its files are good.
  std::string problem_of(std::size_t i, int status, const std::string& svg, const std::string& png,
                         const std::string& log) const {
    if (timed_out_[i])
      return fmt::format(
          "gnuplot did not finish within {:g} s and was killed "
          "(REMORA_GNUPLOT_TIMEOUT sets the limit)",
          timeout_);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
      return gnuplot_failure(status, read_text(log));
    return check_figure(svg, png);
  }

  /// Moves job i's checked files into place: into the transaction, or renamed into the folder.
  std::string place(std::size_t i, const std::string& svg, const std::string& png) {
    if (output_) {
      output_->adopt(svg, jobs_[i].figure.stem + ".svg");
      output_->adopt(png, jobs_[i].figure.stem + ".png");
      return {};
    }
    const std::string final_stem = out_dir_ + "/" + jobs_[i].figure.stem;
    std::error_code ec;
    fs::rename(svg, final_stem + ".svg", ec);
    if (!ec) fs::rename(png, final_stem + ".png", ec);
    return ec ? "cannot rename into place: " + ec.message() : std::string();
  }

  /// Job i ended with `status`: its figure into place, or its failure recorded and no file left.
  void finish(std::size_t i, int status) {
    const std::string tmp = temporary(i), svg = tmp + ".svg", png = tmp + ".png",
                      log = tmp + ".log";
    std::string problem = problem_of(i, status, svg, png, log);
    if (problem.empty()) problem = place(i, svg, png);
    std::error_code ec;
    if (!problem.empty()) {
      failures_[i] = jobs_[i].figure.stem + ": " + problem;
      for (const std::string& f : {svg, png}) fs::remove(f, ec);  // no half-written figure
      for (const char* ext : {".svg", ".png"}) remove_figure(jobs_[i].figure.stem + ext);
    }
    fs::remove(log, ec);
    fs::remove(tmp, ec);
  }

  const std::vector<Job>& jobs_;
  const std::string& out_dir_;
  OutputTransaction* output_;
  std::vector<std::string> failures_;
  std::vector<std::string> bases_;
  std::vector<bool> timed_out_;
  double timeout_;
};

/// Runs the jobs with gnuplot, a few at a time. Each figure is drawn under a temporary name,
/// checked (PNG signature, complete SVG) and renamed into place; a failed figure leaves no file.
FigureReport run_jobs_with_gnuplot(const std::vector<Job>& jobs, const std::string& out_dir,
                                   const std::string& plots_dir, const FigureProgress& progress,
                                   std::vector<std::string> data_files,
                                   OutputTransaction* output = nullptr) {
  FigureReport report;
  report.data_files = std::move(data_files);
  GnuplotBatch batch(jobs, out_dir, output);
  const std::string gnuplot = find_on_path("gnuplot");
  report.skipped_reason = missing_tools(jobs, gnuplot, plots_dir, out_dir);
  if (!report.skipped_reason.empty()) {
    batch.remove_stale();
    return report;
  }
  batch.run(gnuplot, plots_dir, progress);
  batch.collect(report);
  return report;
}

/// Per run, the paper's order: S1a, S1b, S2, S3, ASMC first (the paper shows only ASMC); beside
/// ASMC's, the current it met and, on a route, its heading against the LOS heading.
std::vector<Job> per_run_jobs(const PaperResults& results) {
  std::vector<Job> jobs;
  for (ControllerKind kind : kControllerKinds)
    for (const PaperRun& run : results.runs)
      if (run.scenario.controller == kind) {
        for (Job& job : run_jobs(run.result, run.scenario, true)) jobs.push_back(std::move(job));
        if (kind != ControllerKind::asmc || run.result.csv_path.empty()) continue;
        for (Job& job : disturbance_jobs(run.result, run.scenario)) jobs.push_back(std::move(job));
      }
  return jobs;
}

/// The paper's run of scenario `name` with controller `kind` that wrote a CSV, or null.
const PaperRun* find_run(const PaperResults& results, const std::string& name,
                         ControllerKind kind) {
  for (const PaperRun& r : results.runs)
    if (r.scenario.name == name && r.scenario.controller == kind && !r.result.csv_path.empty())
      return &r;
  return nullptr;
}

using LegendedRuns = std::vector<std::pair<const RunResult*, std::string>>;

/// Scenario `name`'s runs (those that wrote a CSV), the paper's controller order, each with its
/// legend.
LegendedRuns all_controllers(const PaperResults& results, const std::string& name) {
  LegendedRuns runs;
  for (ControllerKind kind : kControllerKinds)
    if (const PaperRun* r = find_run(results, name, kind))
      runs.emplace_back(&r->result, legend(r->result, display_name(kind)));
  return runs;
}

/// Figure 7: S1a and S1b (ASMC) in 3-D.
void add_s1_trajectory(const PaperResults& results, std::vector<Job>& jobs) {
  const PaperRun* s1a = find_run(results, "S1a", ControllerKind::asmc);
  const PaperRun* s1b = find_run(results, "S1b", ControllerKind::asmc);
  if (!s1a || !s1b) return;
  Job job;
  job.figure = {"S1_asmc_trajectory_3d", "S1a and S1b — surge 1 m/s without and with disturbances",
                "3-D trajectories of S1a (nominal) and S1b (±15 % parameters, "
                "current), ASMC.",
                "Figure 7"};
  job.script = "trajectory_3d.gp";
  job.strings = {{"figtitle", fmt::format("S1a and S1b · ASMC · seed {} / {} — 3-D trajectory",
                                          s1a->result.seed, s1b->result.seed)},
                 {"waypoints", ""}};
  add_runs(job, {{&s1a->result, legend(s1a->result, "S1a (nominal, no current)")},
                 {&s1b->result, legend(s1b->result, "S1b (±15 %, current)")}});
  jobs.push_back(std::move(job));
}

/// Figure 9: S2 in the horizontal plane, the three controllers (the paper shows ASMC).
void add_s2_trajectory(const PaperResults& results, std::vector<Job>& jobs) {
  const LegendedRuns runs = all_controllers(results, "S2");
  if (runs.empty()) return;
  Job job;
  job.figure = {"S2_trajectory_xy", "S2 — hold position, current switched on at t = 1 s",
                "Horizontal-plane trajectories of S2 for the three controllers "
                "(the paper shows "
                "ASMC only).",
                "Figure 9"};
  job.script = "trajectory_xy.gp";
  job.strings = {{"figtitle", fmt::format("S2 · ASMC, SMC, CTC-PD · seed {} — xy trajectory",
                                          runs.front().first->seed)},
                 {"waypoints", ""}};
  add_runs(job, runs);
  jobs.push_back(std::move(job));
}

constexpr const char* kS3Section = "S3 — path following, the three controllers";

/// S3's legends, with the distance left for a run that completed without finishing the route.
LegendedRuns routed_legends(const LegendedRuns& runs) {
  LegendedRuns routed;
  routed.reserve(runs.size());
  for (const auto& [r, name] : runs)
    routed.emplace_back(r, r->completed && !r->route_finished
                               ? name + fmt::format(" (route not finished, {:.3g} m to go)",
                                                    r->distance_to_last_waypoint)
                               : name);
  return routed;
}

/// Figure 13: S3's 3-D trajectories with the route's waypoints (the file `waypoints`).
Job s3_trajectory_job(std::uint64_t seed, const std::string& waypoints,
                      const LegendedRuns& routed) {
  Job job;
  job.figure = {"S3_trajectory_3d", kS3Section,
                "3-D trajectories of S3 for the three controllers, with the route's "
                "waypoints (dashed).",
                "Figure 13"};
  job.script = "trajectory_3d.gp";
  job.strings = {{"figtitle", fmt::format("S3 · ASMC, SMC, CTC-PD · seed {} — 3-D "
                                          "trajectory and waypoints",
                                          seed)},
                 {"waypoints", waypoints}};
  add_runs(job, routed);
  return job;
}

/// S3's route from above, with the LOS sphere of `radius` around each waypoint.
Job s3_route_job(std::uint64_t seed, const std::string& waypoints, double radius,
                 const LegendedRuns& routed) {
  Job job;
  job.figure = {"S3_route_xy", kS3Section,
                "S3's route from above for the three controllers: the waypoints, and "
                "the LOS sphere of radius R around each, where the guidance switches to "
                "the next segment.",
                ""};
  job.script = "trajectory_xy.gp";
  job.strings = {{"figtitle", fmt::format("S3 · ASMC, SMC, CTC-PD · seed {} — the route "
                                          "from above",
                                          seed)},
                 {"waypoints", waypoints}};
  job.numbers = {{"radius", radius}};
  add_runs(job, routed);
  return job;
}

/// Figures 14 and 15: the norms of S3's thrusts ‖τ‖ and of its sliding variable ‖σ‖ (log axis).
void add_s3_norms(std::uint64_t seed, const LegendedRuns& runs, std::vector<Job>& jobs) {
  const auto [horizontal, vertical] = thruster_groups(*runs.front().first);
  std::vector<std::string> thrusters = horizontal;
  thrusters.insert(thrusters.end(), vertical.begin(), vertical.end());
  Job tau;
  tau.figure = {"S3_tau_norm", kS3Section,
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
  sigma.figure = {"S3_sigma_norm", kS3Section,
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

/// Figures 13–15: S3, the three controllers; the route's waypoints written beside them.
void add_s3_comparison(const PaperResults& results, const std::string& out_dir,
                       std::vector<Job>& jobs, std::vector<std::string>& data_files) {
  const LegendedRuns runs = all_controllers(results, "S3");
  if (runs.empty()) return;
  const PaperRun* first = nullptr;
  for (ControllerKind kind : kControllerKinds)
    if (first == nullptr) first = find_run(results, "S3", kind);
  const Route* route =
      first != nullptr && first->scenario.route ? &first->scenario.route.value() : nullptr;
  std::string waypoints;
  if (route != nullptr) {
    waypoints = write_waypoints(first->scenario, *route, out_dir);
    data_files.push_back(waypoints);
  }
  const std::uint64_t seed = runs.front().first->seed;
  const LegendedRuns routed = routed_legends(runs);
  jobs.push_back(s3_trajectory_job(seed, waypoints, routed));
  jobs.push_back(s3_route_job(seed, waypoints, route != nullptr ? route->los.radius : 0.0, routed));
  add_s3_norms(seed, runs, jobs);
}

/// The per_parameter finding: S1b with ASMC at the files' seed, each parameter its own sign.
void add_per_parameter_finding(const PaperResults& results, std::vector<Job>& jobs) {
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
              "S1b with ASMC at the files' seed {} in the per_parameter "
              "reading: body angular "
              "velocities; {}.",
              r.result.seed,
              r.result.completed ? std::string("the run completes")
                                 : fmt::format("the yaw rate runs away and the run stops at "
                                               "t = {:.3g} s",
                                               r.result.end_time));
          jobs.push_back(std::move(job));
        }
}

/// The campaigns' own figures (`remora campaign --plot`), drawn in their folders, added to the
/// report with their stems relative to `out_dir`.
void add_campaign_figures(const PaperResults& results, const std::string& out_dir,
                          const std::string& plots_dir, const FigureProgress& progress,
                          FigureReport& report) {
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
  std::vector<Job> jobs = per_run_jobs(results);
  std::vector<std::string> data_files;
  add_s1_trajectory(results, jobs);
  add_s2_trajectory(results, jobs);
  add_s3_comparison(results, out_dir, jobs, data_files);
  add_per_parameter_finding(results, jobs);
  FigureReport report =
      run_jobs_with_gnuplot(jobs, out_dir, plots_dir, progress, std::move(data_files));
  add_campaign_figures(results, out_dir, plots_dir, progress, report);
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
