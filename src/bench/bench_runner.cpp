#include "bench/bench_runner.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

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

}  // namespace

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
  return args;
}

RunnerSummary run_plan(const std::vector<BenchRun>& runs, const RunnerOptions& options) {
  if (options.jobs == 0) throw std::invalid_argument("bench: --jobs must be at least 1");
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec) {
    throw std::runtime_error(options.out_dir + ": cannot create the bench folder: " + ec.message());
  }
  RunnerSummary summary;
  std::vector<const BenchRun*> todo;
  for (const BenchRun& r : runs) {
    if (run_finished(options.out_dir, r)) {
      ++summary.already_done;
    } else if (r.planner != "rb5" && !options.explore_has_planner) {
      summary.failures.push_back(run_folder_name(r) +
                                 ": this rb5 explore has no --planner option, so only planner "
                                 "rb5 can run");
    } else {
      todo.push_back(&r);
    }
  }
  auto say = [&](const std::string& s) {
    if (options.log) options.log(s);
  };
  std::map<pid_t, const BenchRun*> running;
  std::size_t next = 0, finished = 0;
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && running.size() < options.jobs) {
      const BenchRun& r = *todo[next++];
      const fs::path partial = fs::path(options.out_dir) / (run_folder_name(r) + ".partial");
      fs::remove_all(partial, ec);
      fs::remove_all(fs::path(options.out_dir) / run_folder_name(r), ec);
      fs::create_directories(partial, ec);
      std::string error;
      const pid_t pid =
          ec ? -1
             : spawn(options.program,
                     explore_arguments(r, partial.string(), options.explore_has_planner),
                     (partial / "log.txt").string(), error);
      if (pid < 0) {
        summary.failures.push_back(run_folder_name(r) + ": " +
                                   (ec ? partial.string() + ": " + ec.message() : error));
        continue;
      }
      running[pid] = &r;
    }
    if (running.empty()) continue;
    int status = 0;
    struct rusage usage {};
    const pid_t pid = ::wait4(-1, &status, 0, &usage);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("bench: wait4 failed: ") + std::strerror(errno));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;  // not one of ours
    const BenchRun& r = *it->second;
    running.erase(it);
    ++finished;
    const std::string name = run_folder_name(r);
    const fs::path partial = fs::path(options.out_dir) / (name + ".partial");
    const std::string log_path = (partial / "log.txt").string();
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    std::ostringstream line;
    line << "[" << finished << "/" << todo.size() << "] " << name << ": ";
    if (ok) {
      nlohmann::json j = run_json(r);
      const auto seconds = [](const timeval& t) {
        return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
      };
      j["cpu_time_s"] = seconds(usage.ru_utime) + seconds(usage.ru_stime);
      std::ofstream(partial / "run.json") << j.dump(2) << "\n";
      fs::rename(partial, fs::path(options.out_dir) / name, ec);
    }
    if (ok && !ec) {
      ++summary.ran;
      char cpu[64];
      std::snprintf(
          cpu, sizeof cpu, "done (%.1f s CPU)",
          static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
              1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec));
      line << cpu;
    } else {
      const std::string why =
          ok ? "cannot rename the run folder: " + ec.message()
             : (WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                  : "killed by signal " + std::to_string(WTERMSIG(status))) +
                   " (" + last_line(log_path) + "; log " + log_path + ")";
      summary.failures.push_back(name + ": " + why);
      line << "FAILED: " << why;
    }
    say(line.str());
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
