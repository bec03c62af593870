// ptisim sweep, stress and merge: many `ptisim run` jobs over swept settings,
// lighting, plans or scenarios and seeds, run by a local worker pool (or
// emitted for GNU parallel and Slurm), then merged into the paper's Table 5
// and Table 7 layouts. See tools/ptisim/sweep.h for the folder layout.

#include <spawn.h>
#include <sys/wait.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "sim/segmenter/segmenter.h"
#include "slam/core/error.h"
#include "slam/core/json_text.h"
#include "slam/core/output_dir.h"
#include "slam/core/text_file.h"
#include "slam/pipeline/system.h"
#include "tools/ptisim/campaign.h"
#include "tools/ptisim/common.h"
#include "tools/ptisim/run_report.h"
#include "tools/ptisim/sweep.h"

extern char** environ;

namespace ptisim::tools {
namespace fs = std::filesystem;
namespace {

struct SweepCliOptions {
  std::string kind = "sweep";     // "stress" or "campaign"
  std::vector<std::string> sets;  // key=LIST (one value: fixed, more: swept)
  std::string lighting, plan;     // lists
  std::string scenarios = "normal,rapid_rotation,light_change";  // stress
  std::string seeds = "1";
  bool seeds_given = false;  // --seeds was on the command line
  int runs = 10;             // stress: seeds 1..runs unless --seeds
  // campaign: how many scenarios, drawn under which seed, of which towers.
  int count = 50;
  uint64_t campaign_seed = 1;
  std::string family = "miniature";
  int jobs = 1;
  std::string emit_jobs;
  std::string out;
  bool force = false, resume = false;
  bool quiet = false;  // only failed jobs and the summary
  // Passed to every job unchanged ("" or false: run's default).
  std::string scene, mode, config, size, segmenter, hfov, spp, gnss, vocabulary;
  bool render_in_turn = false;
  int frames = 0;
};

// `ptisim run` options every job shares.
std::vector<std::string> FixedArgs(const SweepCliOptions& o) {
  std::vector<std::string> args;
  const auto add = [&](const char* option, const std::string& value) {
    if (value.empty()) return;
    args.push_back(option);
    args.push_back(value);
  };
  // A file the user named from here is given to the jobs as an absolute
  // path (a built-in name that is no file here stays as it is); a value is
  // never taken for a file, even where one of its name exists.
  const auto add_file = [&](const char* option, const std::string& path) {
    add(option, !path.empty() && fs::exists(path) ? fs::absolute(path).string() : path);
  };
  add_file("--scene", o.scene);
  add("--mode", o.mode);
  add_file("--config", o.config);
  add("--size", o.size);
  add("--segmenter", o.segmenter);
  add("--hfov-deg", o.hfov);
  add("--spp", o.spp);
  add("--gnss", o.gnss);
  add_file("--vocabulary", o.vocabulary);
  if (o.render_in_turn) args.push_back("--render-in-turn");
  if (o.frames > 0) add("--frames", std::to_string(o.frames));
  return args;
}

// A campaign's jobs: its drawn scenarios, each with the --set values every
// job shares (one value each; a drawn key cannot be fixed).
std::vector<SweepJob> PlanCampaign(const SweepCliOptions& o) {
  std::vector<std::string> fixed = FixedArgs(o);
  for (const std::string& set : o.sets) {
    const SweepAxis axis = SetAxis(set);
    if (axis.values.size() != 1 || IsDrawnKey(axis.name)) {
      throw slam::InputError(
          slam::InputLocation{"--set", 0, 0, ""},
          "'" + set +
              "': a campaign draws its scenarios; --set takes one value, and not for "
              "plan.radius_m, altitude_m, gimbal, start_angle_deg, direction or "
              "lighting.sun (see ptisim campaign --help)");
    }
    fixed.insert(fixed.end(), axis.values[0].args.begin(), axis.values[0].args.end());
  }
  return CampaignJobs(DrawScenarios(ParseCampaignFamily(o.family),
                                    static_cast<size_t>(o.count), o.campaign_seed),
                      fixed);
}

std::vector<SweepJob> Plan(const SweepCliOptions& o) {
  if (o.kind == "campaign") return PlanCampaign(o);
  std::vector<SweepAxis> axes;
  std::vector<std::string> fixed = FixedArgs(o);
  for (const std::string& set : o.sets) {
    SweepAxis axis = SetAxis(set);
    if (axis.values.size() == 1) {
      fixed.insert(fixed.end(), axis.values[0].args.begin(), axis.values[0].args.end());
    } else {
      axes.push_back(std::move(axis));
    }
  }
  if (o.kind == "stress") axes.insert(axes.begin(), ScenarioAxis(o.scenarios));
  if (!o.plan.empty()) axes.push_back(PlanAxis(o.plan));
  if (!o.lighting.empty()) axes.push_back(LightingAxis(o.lighting));
  const bool by_runs = o.kind == "stress" && !o.seeds_given;
  return ExpandSweep(axes, ParseSeeds(by_runs ? std::to_string(o.runs) : o.seeds), fixed);
}

// Checks every job's command line as `ptisim run` would, before anything is
// written or run; jobs that differ only in their seed are checked once.
void CheckJobs(const std::vector<SweepJob>& jobs) {
  std::set<std::vector<std::string>> checked;
  for (const SweepJob& job : jobs) {
    const std::vector<std::string> without_seed(job.args.begin(), job.args.end() - 2);
    if (!checked.insert(without_seed).second) continue;
    try {
      CheckRunArguments(job.args);
    } catch (const slam::InputError& e) {
      throw slam::InputError(job.name + " (" + job.cell + "): " + e.what());
    }
  }
}

// The files the jobs read (--scene, --plan, --lighting, --config,
// --vocabulary values), which no --force may replace.
std::vector<std::string> JobInputs(const std::vector<SweepJob>& jobs) {
  std::set<std::string> inputs;
  for (const SweepJob& job : jobs) {
    for (size_t i = 0; i + 1 < job.args.size(); ++i) {
      const std::string& a = job.args[i];
      if (a == "--scene" || a == "--plan" || a == "--lighting" || a == "--config" ||
          a == "--vocabulary")
        inputs.insert(ResolveDataPath(job.args[i + 1]));
    }
  }
  return {inputs.begin(), inputs.end()};
}

// Runs `line` under /bin/sh; its exit status (128 + signal when killed).
int RunShell(const std::string& line) {
  const char* argv[] = {"/bin/sh", "-c", line.c_str(), nullptr};
  pid_t pid = 0;
  if (posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ) !=
      0)
    return 127;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return 127;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

// The last lines of a job's log, for its failure message.
std::string LogTail(const std::string& path, size_t lines) {
  std::string text;
  try {
    text = slam::ReadTextFile(path);
  } catch (const slam::InputError&) {
    return "(no log)";
  }
  size_t at = text.size();
  for (size_t n = 0; n <= lines && at != std::string::npos && at > 0; ++n)
    at = text.rfind('\n', at - 1);
  return at == std::string::npos ? text : text.substr(at + 1);
}

// One line about a finished job.
std::string JobLine(const nlohmann::json& report) {
  const nlohmann::json& ate = report.value("ate", nlohmann::json::object());
  const nlohmann::json& o = report.value("objects", nlohmann::json::object());
  const nlohmann::json& g = report.value("geo", nlohmann::json::object());
  char line[256];
  std::string text =
      report.value("success", nlohmann::json::object()).value("success", false)
          ? "success"
          : "FAILED";
  if (ate.contains("sim3") && ate["sim3"].contains("rmse_m")) {
    std::snprintf(line, sizeof(line), ", ATE %.2f cm",
                  100.0 * ate["sim3"]["rmse_m"].get<double>());
    text += line;
  }
  if (o.contains("truth_visible")) {
    std::snprintf(line, sizeof(line), "; objects %d of %d, association %s",
                  o.value("mapped_visible", 0), o.value("truth_visible", 0),
                  g.value("association_correct", false) ? "right" : "wrong");
    text += line;
  }
  return text;
}

// Creates (or, with --resume, reopens) the sweep folder and writes its
// manifest and job list; the jobs still to run.
std::vector<size_t> PrepareFolder(const SweepCliOptions& o,
                                  const std::vector<SweepJob>& jobs,
                                  const std::vector<std::string>& commands) {
  const nlohmann::json manifest = SweepManifest(jobs, commands, o.kind);
  const std::string manifest_path = o.out + "/sweep.json";
  const bool exists = fs::exists(o.out) && !fs::is_empty(o.out);
  if (exists && o.resume) {
    nlohmann::json old;
    try {
      old = nlohmann::json::parse(slam::ReadTextFile(manifest_path));
    } catch (const std::exception& e) {
      throw slam::InputError(
          slam::InputLocation{manifest_path, 0, 0, ""},
          std::string("--resume needs the sweep's manifest: ") + e.what());
    }
    if (old != manifest) {
      throw slam::InputError(slam::InputLocation{"--resume", 0, 0, ""},
                             o.out +
                                 " holds a different sweep (its jobs differ from these "
                                 "options); use a new --out or --force");
    }
  } else if (exists && !o.force) {
    throw slam::InputError(slam::InputLocation{"--out", 0, 0, ""},
                           o.out +
                               " exists and is not empty; --resume continues the sweep "
                               "in it, --force replaces it");
  } else if (exists) {
    slam::CheckReplaceableFolder({o.out, true, JobInputs(jobs)});
    fs::remove_all(o.out);
  }
  fs::create_directories(o.out + "/runs");
  fs::create_directories(o.out + "/logs");
  slam::WriteOutputMarker(o.out);
  slam::WriteTextFile(manifest_path, slam::JsonText(manifest));
  std::string lines;
  for (const std::string& c : commands) lines += c + "\n";
  slam::WriteTextFile(o.out + "/jobs.txt", lines);
  std::vector<size_t> todo;
  for (size_t i = 0; i < jobs.size(); ++i) {
    if (!fs::exists(o.out + "/runs/" + jobs[i].name + "/report.json")) todo.push_back(i);
  }
  return todo;
}

// Runs the jobs on `workers` threads, a line per finished job (with `quiet`,
// per failed job only); false when a job reported bad input (exit 2), after
// which no new job starts.
bool RunPool(const std::vector<SweepJob>& jobs, const std::vector<std::string>& commands,
             const std::vector<size_t>& todo, int workers, const std::string& out,
             bool quiet) {
  std::atomic<size_t> next{0};
  std::atomic<bool> bad_input{false};
  std::mutex print;
  size_t done = 0;
  const auto start = std::chrono::steady_clock::now();
  const auto work = [&] {
    while (!bad_input) {
      const size_t k = next++;
      if (k >= todo.size()) return;
      const SweepJob& job = jobs[todo[k]];
      const auto job_start = std::chrono::steady_clock::now();
      const int code = RunShell(commands[todo[k]]);
      const double s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - job_start)
              .count();
      const std::string log = out + "/logs/" + job.name + ".log";
      std::string what;
      if (code == 0) {
        try {
          what = JobLine(nlohmann::json::parse(
              slam::ReadTextFile(out + "/runs/" + job.name + "/report.json")));
        } catch (const std::exception& e) {
          what = std::string("no readable report.json: ") + e.what();
        }
      } else {
        if (code == 2) bad_input = true;
        what = "exit " + std::to_string(code) + ", see " + log + ":\n" + LogTail(log, 3);
      }
      std::lock_guard<std::mutex> lock(print);
      ++done;
      if (quiet && code == 0) continue;
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(stderr, "[%zu/%zu] %s (%s, seed %llu) %.0f s: %s (%.0f s elapsed)\n",
                   done, todo.size(), job.name.c_str(), job.cell.c_str(),
                   static_cast<unsigned long long>(job.seed), s, what.c_str(), elapsed);
    }
  };
  std::vector<std::thread> threads;
  for (int i = 0; i < std::max(1, workers); ++i) threads.emplace_back(work);
  for (std::thread& t : threads) t.join();
  return !bad_input;
}

// Merges `dirs` and writes results.csv, summary.md and summary.json into
// `out` (none when empty); prints the summary. Returns it.
std::string MergeAndWrite(const std::vector<std::string>& dirs, const std::string& out) {
  const MergeInput input = ReadResults(dirs);
  const std::vector<CellSummary> cells = SummarizeCells(input.results);
  const std::string summary = FormatSummary(input, cells);
  if (!out.empty()) {
    fs::create_directories(out);
    slam::WriteTextFile(out + "/results.csv", ResultsCsv(input.results));
    slam::WriteTextFile(out + "/summary.md", summary);
    slam::WriteTextFile(out + "/summary.json", slam::JsonText(SummaryJson(input, cells)));
    WriteSweepReport(out, input, cells, summary);
  }
  std::printf("%s", summary.c_str());
  return summary;
}

void RunSweep(const SweepCliOptions& o) {
  if (!o.emit_jobs.empty() && o.resume) {
    throw slam::InputError(
        slam::InputLocation{"--emit-jobs", 0, 0, ""},
        "--emit-jobs writes the jobs without running them; drop --resume");
  }
  const std::vector<SweepJob> jobs = Plan(o);
  CheckJobs(jobs);
  const std::string ptisim = fs::read_symlink("/proc/self/exe").string();
  const std::string out = fs::absolute(o.out).lexically_normal().string();
  SweepCliOptions absolute = o;
  absolute.out = out;
  std::vector<std::string> commands;
  for (const SweepJob& job : jobs) commands.push_back(JobCommand(ptisim, job, out));
  if (!o.emit_jobs.empty()) {
    for (const std::string& file : {o.emit_jobs, o.emit_jobs + ".sbatch"})
      slam::CheckWritableFile({file, o.force, JobInputs(jobs), "--emit-jobs"});
  }
  const bool fresh = !fs::exists(out) || fs::is_empty(out);
  const std::vector<size_t> todo = PrepareFolder(absolute, jobs, commands);

  if (!o.emit_jobs.empty()) {
    std::string lines;
    for (const std::string& c : commands) lines += c + "\n";
    const std::string file = fs::absolute(o.emit_jobs).string();
    slam::WriteTextFile(file, lines);
    slam::WriteTextFile(file + ".sbatch", SlurmArrayScript(file, jobs.size(), out));
    std::printf(
        "wrote %zu jobs to %s and a Slurm array script to %s.sbatch; run them with\n"
        "  parallel -j %d < %s    or    sbatch %s.sbatch\n"
        "then merge: ptisim merge %s\n",
        jobs.size(), file.c_str(), file.c_str(), std::max(1, o.jobs), file.c_str(),
        file.c_str(), out.c_str());
    return;
  }
  std::fprintf(stderr,
               "%s: %zu jobs (%zu to run, %zu done before) on %d workers into %s\n",
               o.kind.c_str(), jobs.size(), todo.size(), jobs.size() - todo.size(),
               o.jobs, out.c_str());
  if (!RunPool(jobs, commands, todo, o.jobs, out, o.quiet)) {
    // Bad input leaves no partial output: a folder this call made and no job
    // finished in goes again.
    bool any_report = false;
    for (const SweepJob& job : jobs)
      any_report = any_report || fs::exists(out + "/runs/" + job.name + "/report.json");
    if (fresh && !any_report) fs::remove_all(out);
    throw slam::InputError(slam::InputLocation{"--set", 0, 0, ""},
                           "a job rejected its input (exit 2, its log above); fix the "
                           "options and rerun with --resume");
  }
  MergeAndWrite({out}, out);
  std::printf("wrote %s (results.csv, summary.md, summary.json, runs/, logs/)\n",
              out.c_str());
}

// The options of sweep, stress and campaign; a campaign draws the plan's
// orbit, the lighting, the scene and the image size, so it takes none of them.
void AddSweepOptions(CLI::App* cmd, SweepCliOptions* o) {
  const bool campaign = o->kind == "campaign";
  cmd->add_option(
      "--set", o->sets,
      campaign ? "KEY=VALUE: a `ptisim run` --set option of every job (not a key "
                 "the campaign draws); repeatable"
               : "KEY=LIST: a `ptisim run` --set key swept over a comma list with "
                 "ranges lo..hi[..step] (one value: set in every job); repeatable");
  if (!campaign) {
    cmd->add_option("--plan", o->plan, "flight plans, comma list (names or files)");
    cmd->add_option("--lighting", o->lighting,
                    "lighting scenarios, comma list (names in scenes/lighting or files)");
  }
  cmd->add_option("--jobs", o->jobs,
                  "jobs at a time on this machine (each uses 2 threads)")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option(
      "--emit-jobs", o->emit_jobs,
      "write one command per job to FILE (for GNU parallel) and FILE.sbatch (a "
      "Slurm array) instead of running them");
  cmd->add_option("--out", o->out, campaign ? "campaign folder" : "sweep folder")
      ->required();
  cmd->add_flag("--force", o->force, "replace an existing sweep folder or jobs file");
  cmd->add_flag("--resume", o->resume,
                "continue the same sweep in --out: run only the jobs without a report");
  cmd->add_flag("--quiet", o->quiet,
                "print only failed jobs and the summary, not a line per job");
  // `ptisim run`'s own flags, checked as run checks them, for every job.
  if (!campaign) cmd->add_option("--scene", o->scene, "scene YAML of every job");
  AddModeFlag(cmd, &o->mode);
  cmd->add_option("--config", o->config, "SLAM settings YAML of every job");
  cmd->add_option("--vocabulary", o->vocabulary, "vocabulary file of every job");
  if (!campaign) cmd->add_option("--size", o->size, "image size WxH of every job");
  AddHfovFlag(cmd, &o->hfov);
  AddSppFlag(cmd, &o->spp);
  AddSegmenterFlag(cmd, &o->segmenter);
  AddGnssFlag(cmd, &o->gnss);
  AddRenderInTurnFlag(cmd, &o->render_in_turn);
  cmd->add_option("--frames", o->frames, "only the first K frames of every job (0: all)")
      ->check(CLI::NonNegativeNumber);
}

}  // namespace

void AddSweepCommands(CLI::App* app) {
  auto sweep = std::make_shared<SweepCliOptions>();
  CLI::App* s = app->add_subcommand(
      "sweep",
      "Run `ptisim run` over swept settings, lighting and plans times seeds; print the "
      "Table 5 layout and the recommended window N");
  AddSweepOptions(s, sweep.get());
  s->add_option("--seeds", sweep->seeds, "a count K (seeds 1..K) or a list (3,7,11..20)")
      ->capture_default_str()
      ->each([sweep](const std::string&) { sweep->seeds_given = true; });
  s->callback([sweep] { RunSweep(*sweep); });

  auto stress = std::make_shared<SweepCliOptions>();
  stress->kind = "stress";
  CLI::App* t = app->add_subcommand(
      "stress",
      "Run the robustness scenarios (Section 4.6) over seeds; print the Table 7 layout");
  AddSweepOptions(t, stress.get());
  t->add_option("--scenarios", stress->scenarios,
                "normal, rapid_rotation, light_change, against_sun, flashes (comma list)")
      ->capture_default_str();
  t->add_option("--runs", stress->runs, "runs per scenario (seeds 1..runs)")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  t->add_option("--seeds", stress->seeds, "seeds instead of --runs (list, ranges)")
      ->each([stress](const std::string&) { stress->seeds_given = true; });
  t->callback([stress] { RunSweep(*stress); });

  auto campaign = std::make_shared<SweepCliOptions>();
  campaign->kind = "campaign";
  CLI::App* c = app->add_subcommand(
      "campaign",
      "Run `ptisim run` on scenarios drawn at random (orbit, gimbal target, sun, "
      "lighting profile, image size, world seed; docs/campaign.md); print their "
      "distribution and the worst five");
  AddSweepOptions(c, campaign.get());
  c->add_option("--count", campaign->count, "scenarios to draw")
      ->check(CLI::Range(1, static_cast<int>(kMaxSweepJobs)))
      ->capture_default_str();
  c->add_option("--campaign-seed", campaign->campaign_seed,
                "the seed the scenarios are drawn with (the same seed, the same "
                "scenarios)")
      ->check(kSeedCheck)
      ->capture_default_str();
  c->add_option("--family", campaign->family,
                "miniature (the rooftop T tower) or full-size (tower_35kv_t and "
                "double_circuit)")
      ->check(CLI::IsMember({"miniature", "full-size"}))
      ->capture_default_str();
  c->callback([campaign] { RunSweep(*campaign); });

  auto dirs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto force = std::make_shared<bool>(false);
  CLI::App* m = app->add_subcommand(
      "merge",
      "Merge sweep folders or run folders into one table (missing or corrupt jobs are "
      "listed, the rest merged)");
  m->add_option("dirs", *dirs, "sweep folders (sweep.json) or `ptisim run` folders")
      ->required();
  m->add_option("--out", *out,
                "also write results.csv, summary.md and summary.json here");
  m->add_flag("--force", *force, "replace existing files in --out");
  m->callback([dirs, out, force] {
    if (!out->empty()) {
      for (const char* f : {"/results.csv", "/summary.md", "/summary.json", "/report.md"})
        slam::CheckWritableFile({*out + f, *force, {}, "--out"});
    }
    MergeAndWrite(*dirs, *out);
  });
}

}  // namespace ptisim::tools
