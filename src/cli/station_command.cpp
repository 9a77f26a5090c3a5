// `rb5 station`: the base station (docs/station.md). `rb5 station --config station.yaml` runs the
// base side of every configured robot's link and the web page until SIGINT/SIGTERM;
// `rb5 station adduser --users FILE --name N --right drive` adds a user (password from stdin).
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>
#include <thread>

#include "cli/commands.hpp"
#include "station/password_hash.hpp"
#include "station/station_config.hpp"
#include "station/station_process.hpp"

namespace rb5::cli {
namespace {

volatile std::sig_atomic_t g_station_stop = 0;
extern "C" void on_station_signal(int signal) {
  g_station_stop = signal;
}

struct StationArgs {
  std::string config_path;
  std::string web_dir = RB5_STATION_WEB_DIR;
  std::string vendor_dir = RB5_STATION_VENDOR_DIR;
  double duration_s = 0.0;
};

struct AddUserArgs {
  std::string users_path;
  std::string name;
  std::string right = "drive";
  bool replace = false;
};

/// One line from stdin, without echo when it is a terminal.
std::string read_password() {
  const bool tty = ::isatty(STDIN_FILENO) != 0;
  termios old{};
  if (tty) {
    std::fprintf(stderr, "password: ");
    ::tcgetattr(STDIN_FILENO, &old);
    termios quiet = old;
    quiet.c_lflag &= ~static_cast<tcflag_t>(ECHO);
    ::tcsetattr(STDIN_FILENO, TCSANOW, &quiet);
  }
  std::string line;
  std::getline(std::cin, line);
  if (tty) {
    ::tcsetattr(STDIN_FILENO, TCSANOW, &old);
    std::fprintf(stderr, "\n");
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return line;
}

void add_user(const AddUserArgs& a) {
  const auto right = station::parse_right(a.right);
  if (!right) throw std::invalid_argument("--right must be view or drive");
  const std::string password = read_password();
  if (password.size() < 8)
    throw std::invalid_argument("the password must be at least 8 characters");
  station::save_user(a.users_path, {a.name, *right, station::hash_password(password)}, a.replace);
  std::printf("%s: user %s (%s) saved\n", a.users_path.c_str(), a.name.c_str(), a.right.c_str());
}

void run_station(const StationArgs& a) {
  const auto config = station::load_station_config(a.config_path);
  auto users = station::load_users(config.users_file);
  if (users.empty() && !config.allow_viewers)
    std::fprintf(stderr,
                 "rb5 station: warning: no users (%s) and viewers not allowed: nobody can "
                 "open the page; add one with rb5 station adduser\n",
                 config.users_file.empty() ? "users_file not set" : config.users_file.c_str());
  station::StationProcess process(config, std::move(users), {a.web_dir, a.vendor_dir});
  std::signal(SIGINT, on_station_signal);
  std::signal(SIGTERM, on_station_signal);
  process.start();
  std::printf("rb5 station: http://%s/ (port %u), %zu robot(s) over %s\n", config.listen.c_str(),
              process.port(), config.robots.size(),
              config.radio == station::StationRadio::rn2903 ? "LoRa (RN2903)" : "UDP");
  std::fflush(stdout);
  while (!g_station_stop && (a.duration_s <= 0.0 || process.now_s() < a.duration_s))
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  process.stop();
}

}  // namespace

void add_station_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("station", "the base station: web page + teleop link");
  auto args = std::make_shared<StationArgs>();
  cmd->add_option("--config", args->config_path, "station.yaml (docs/station.md)");
  cmd->add_option("--web", args->web_dir, "the page's files")->check(CLI::ExistingDirectory);
  cmd->add_option("--vendor", args->vendor_dir, "node_modules with nipplejs");
  cmd->add_option("--duration", args->duration_s, "stop after this many seconds (0: run)")
      ->check(CLI::Range(0.0, 1e9));
  cmd->require_subcommand(0, 1);

  auto* add = cmd->add_subcommand("adduser", "add a user (password read from stdin)");
  auto user = std::make_shared<AddUserArgs>();
  add->add_option("--users", user->users_path, "the users file (station.yaml users_file)")
      ->required();
  add->add_option("--name", user->name, "user name")->required();
  add->add_option("--right", user->right, "view or drive")->check(CLI::IsMember({"view", "drive"}));
  add->add_flag("--replace", user->replace, "change an existing user's password / right");
  add->callback([user] { add_user(*user); });

  cmd->callback([cmd, args] {
    if (!cmd->get_subcommands().empty()) return;
    if (args->config_path.empty()) throw CLI::RequiredError("--config");
    run_station(*args);
  });
}

}  // namespace rb5::cli
