#include "bench/bench_runner.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "bench/bench_folder.hpp"

extern char** environ;

namespace rb5::bench {

namespace fs = std::filesystem;

namespace {

/// Starts `program args...` with stdout and stderr to `log_path`; returns the pid or -1.
pid_t spawn(const std::string& program, const std::vector<std::string>& args,
            const std::string& log_path, std::string& error) {
  std::vector<std::string> argv_s;
  argv_s.push_back(program);
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    error = program + ": cannot start: " + std::strerror(rc);
    return -1;
  }
  return pid;
}

std::string last_line(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string duration_text(double s) {
  const long total = std::lround(std::max(0.0, s));
  char buf[48];
  if (total >= 3600) {
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", total / 3600, (total / 60) % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ldm%02lds", total / 60, total % 60);
  }
  return buf;
}

double seconds(const timeval& t) {
  return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
}

// A running run: what it is, when it started, whether it was killed at the wall-clock limit.
struct Running {
  const BenchRun* run = nullptr;
  double started_s = 0.0;
  bool killed = false;
};

}  // namespace

std::string progress_text(double elapsed_s, std::size_t finished, std::size_t todo) {
  std::string s = "elapsed " + duration_text(elapsed_s) + ", ETA ";
  if (finished == 0 || finished > todo) return s + "?";
  return s + duration_text(elapsed_s / static_cast<double>(finished) *
                           static_cast<double>(todo - finished));
}

std::vector<std::string> explore_arguments(const BenchRun& run, const std::string& run_dir,
                                           bool pass_planner) {
  std::vector<std::string> args = {"explore", "--world", run.world.path};
  if (pass_planner) {
    args.push_back("--planner");
    args.push_back(run.planner);
  }
  const std::vector<std::string> rest = {"--rate",     rate_text(run.rate_hz),
                                         "--seed",     std::to_string(run.seed),
                                         "--max-time", nlohmann::json(run.max_time_s).dump(),
                                         "--out",      run_dir,
                                         "--quiet"};
  args.insert(args.end(), rest.begin(), rest.end());
  if (!run.config_path.empty()) {
    args.push_back("--config");
    args.push_back(run.config_path);
  }
  return args;
}

namespace {

// The runs still to do: not finished in out_dir (or timed out under a shorter limit than now).
std::vector<const BenchRun*> runs_to_do(const std::vector<BenchRun>& runs,
                                        const RunnerOptions& options, RunnerSummary& summary) {
  std::vector<const BenchRun*> todo;
  for (const BenchRun& r : runs) {
    const double timed_out_at = recorded_timeout_s(options.out_dir, r);
    const bool longer_limit_now = timed_out_at > 0.0 && (options.run_timeout_s == 0.0 ||
                                                         options.run_timeout_s > timed_out_at);
    if (run_finished(options.out_dir, r) && !longer_limit_now) {
      ++summary.already_done;
    } else if (r.planner != "rb5" && !options.explore_has_planner) {
      summary.failures.push_back(run_folder_name(r) +
                                 ": this rb5 explore has no --planner option, so only planner "
                                 "rb5 can run");
    } else {
      todo.push_back(&r);
    }
  }
  return todo;
}

// Starts one run in a fresh <name>.partial folder; returns its pid, or -1 with the failure noted.
pid_t start_run(const BenchRun& r, const RunnerOptions& options, RunnerSummary& summary) {
  std::error_code ec;
  const fs::path partial = fs::path(options.out_dir) / (run_folder_name(r) + ".partial");
  fs::remove_all(partial, ec);
  fs::remove_all(fs::path(options.out_dir) / run_folder_name(r), ec);
  fs::create_directories(partial, ec);
  std::string error;
  const pid_t pid = ec ? -1
                       : spawn(options.program,
                               explore_arguments(r, partial.string(), options.explore_has_planner),
                               (partial / "log.txt").string(), error);
  if (pid < 0) {
    summary.failures.push_back(run_folder_name(r) + ": " +
                               (ec ? partial.string() + ": " + ec.message() : error));
  }
  return pid;
}

// Records one ended run: run.json (and a timed-out metrics.json), the folder renamed from
// .partial, the summary counts. Returns the outcome text for the progress line.
std::string record_run(const BenchRun& r, int status, bool killed, double wall_s, double cpu_s,
                       const RunnerOptions& options, RunnerSummary& summary) {
  const std::string name = run_folder_name(r);
  const fs::path partial = fs::path(options.out_dir) / (name + ".partial");
  const std::string log_path = (partial / "log.txt").string();
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  const bool timed_out = !ok && killed;
  std::error_code ec;
  if (ok || timed_out) {
    nlohmann::json j = run_json(r);
    j["cpu_time_s"] = cpu_s;
    if (timed_out) {
      j["timeout_s"] = options.run_timeout_s;
      std::ofstream(partial / "metrics.json")
          << timed_out_metrics(r, wall_s, options.run_timeout_s).dump(2) << "\n";
    }
    std::ofstream(partial / "run.json") << j.dump(2) << "\n";
    fs::rename(partial, fs::path(options.out_dir) / name, ec);
  }
  char text[96];
  if ((ok || timed_out) && !ec) {
    ++summary.ran;
    if (timed_out) {
      summary.timed_out.push_back(name);
      std::snprintf(text, sizeof text, "TIMED OUT after %.0f s wall (limit %.0f s), recorded",
                    wall_s, options.run_timeout_s);
    } else {
      std::snprintf(text, sizeof text, "done (%.1f s CPU, %.1f s wall)", cpu_s, wall_s);
    }
    return text;
  }
  const std::string why =
      ok || timed_out
          ? "cannot rename the run folder: " + ec.message()
          : (WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                               : "killed by signal " + std::to_string(WTERMSIG(status))) +
                " (" + last_line(log_path) + "; log " + log_path + ")";
  summary.failures.push_back(name + ": " + why);
  return "FAILED: " + why;
}

}  // namespace

RunnerSummary run_plan(const std::vector<BenchRun>& runs, const RunnerOptions& options) {
  if (options.jobs == 0) throw std::invalid_argument("bench: --jobs must be at least 1");
  if (!(options.run_timeout_s >= 0.0) || !std::isfinite(options.run_timeout_s)) {
    throw std::invalid_argument("bench: the run timeout must be a number of seconds >= 0");
  }
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec) {
    throw std::runtime_error(options.out_dir + ": cannot create the bench folder: " + ec.message());
  }
  RunnerSummary summary;
  const std::vector<const BenchRun*> todo = runs_to_do(runs, options, summary);
  const double t0 = now_s();
  std::map<pid_t, Running> running;
  std::size_t next = 0, finished = 0;
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && running.size() < options.jobs) {
      const BenchRun& r = *todo[next++];
      const pid_t pid = start_run(r, options, summary);
      if (pid >= 0) running[pid] = {&r, now_s(), false};
    }
    if (running.empty()) continue;
    int status = 0;
    struct rusage usage {};
    // With a limit, look every 0.1 s (and kill runs over it); without, block until one ends.
    const bool limited = options.run_timeout_s > 0.0;
    const pid_t pid = ::wait4(-1, &status, limited ? WNOHANG : 0, &usage);
    if (pid == 0) {
      for (auto& [p, run] : running) {
        if (!run.killed && now_s() - run.started_s > options.run_timeout_s) {
          ::kill(p, SIGKILL);  // a run stuck inside a planning step ignores nothing softer
          run.killed = true;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      continue;
    }
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("bench: wait4 failed: ") + std::strerror(errno));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;  // not one of ours
    const Running ended = it->second;
    running.erase(it);
    ++finished;
    const std::string outcome =
        record_run(*ended.run, status, ended.killed, now_s() - ended.started_s,
                   seconds(usage.ru_utime) + seconds(usage.ru_stime), options, summary);
    if (options.log) {
      std::ostringstream line;  // (a string sum here trips GCC 12's -Wrestrict false positive)
      line << "[" << finished << "/" << todo.size() << ", "
           << progress_text(now_s() - t0, finished, todo.size()) << "] "
           << run_folder_name(*ended.run) << ": " << outcome;
      options.log(line.str());
    }
  }
  return summary;
}

bool explore_supports_planner(const std::string& program) {
  const fs::path log = fs::temp_directory_path() / ("rb5_bench_help_" + std::to_string(::getpid()));
  std::string error;
  const pid_t pid = spawn(program, {"explore", "--help"}, log.string(), error);
  if (pid < 0) throw std::runtime_error(error);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::ifstream in(log);
  std::ostringstream text;
  text << in.rdbuf();
  in.close();
  std::error_code ec;
  fs::remove(log, ec);
  return text.str().find("--planner") != std::string::npos;
}

}  // namespace rb5::bench
