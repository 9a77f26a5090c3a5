// Runs the real rb5-motor-emulator as a child process and reads its JSON event lines.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace rb5::testing {

class EmulatorProcess {
 public:
  explicit EmulatorProcess(std::vector<std::string> args) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
    std::string program = RB5_MOTOR_EMULATOR;
    std::vector<char*> argv{program.data()};
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int rc =
        ::posix_spawn(&pid_, RB5_MOTOR_EMULATOR, &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[1]);
    out_fd_ = fds[0];
    if (rc != 0) throw std::runtime_error("cannot start " RB5_MOTOR_EMULATOR);
  }
  ~EmulatorProcess() { terminate(); }
  EmulatorProcess(const EmulatorProcess&) = delete;
  EmulatorProcess& operator=(const EmulatorProcess&) = delete;

  /// Next JSON event within `timeout`, or nullopt.
  std::optional<nlohmann::json> next_event(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto nl = buffer_.find('\n');
      if (nl != std::string::npos) {
        std::string line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        auto j = nlohmann::json::parse(line, nullptr, false);
        if (!j.is_discarded()) {
          events_.push_back(j);
          return j;
        }
        continue;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0 || out_fd_ < 0) return std::nullopt;
      pollfd p{out_fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
      char chunk[4096];
      const ssize_t n = ::read(out_fd_, chunk, sizeof chunk);
      if (n <= 0) {
        ::close(out_fd_);
        out_fd_ = -1;
        continue;
      }
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }

  /// Reads events until one satisfies `match` (returned) or `timeout` passes.
  std::optional<nlohmann::json> wait_for(const std::function<bool(const nlohmann::json&)>& match,
                                         std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      auto e = next_event(left);
      if (e && match(*e)) return e;
    }
    return std::nullopt;
  }
  std::optional<nlohmann::json> wait_for_event(const std::string& name,
                                               std::chrono::milliseconds timeout) {
    return wait_for([&](const nlohmann::json& j) { return j.value("event", "") == name; }, timeout);
  }

  /// SIGTERM and reap; returns the exit status.
  int terminate() {
    if (pid_ <= 0) return exit_status_;
    ::kill(pid_, SIGTERM);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    if (out_fd_ >= 0) {
      // Keep what it printed on the way out (the "exit" event).
      char chunk[4096];
      ssize_t n;
      while ((n = ::read(out_fd_, chunk, sizeof chunk)) > 0) {
        buffer_.append(chunk, static_cast<std::size_t>(n));
      }
      ::close(out_fd_);
      out_fd_ = -1;
    }
    while (next_event(std::chrono::milliseconds(0))) {
    }
    exit_status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return exit_status_;
  }

  const std::vector<nlohmann::json>& events() const { return events_; }

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1;
  int exit_status_ = -1;
  std::string buffer_;
  std::vector<nlohmann::json> events_;
};

}  // namespace rb5::testing
