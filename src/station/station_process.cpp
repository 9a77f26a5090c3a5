#include "station/station_process.hpp"

#include <fstream>
#include <stdexcept>
#include <utility>

#include "radio/key_file.hpp"
#include "radio/rn2903_driver.hpp"
#include "radio/tx_scheduler.hpp"
#include "radio/udp_transport.hpp"

namespace rb5::station {
namespace {

struct HostPort {
  std::string host;
  unsigned short port = 0;
};
/// station_config.cpp checked the form already.
HostPort split(const std::string& text) {
  const auto colon = text.rfind(':');
  return {text.substr(0, colon), static_cast<unsigned short>(std::stoul(text.substr(colon + 1)))};
}

}  // namespace

radio::LinkTiming wifi_link_timing() {
  return {0.05, 0.1};
}

StationProcess::StationProcess(const StationFileConfig& config, std::vector<UserAccount> users,
                               const StationPaths& paths, StationProcessOptions options)
    : epoch_(std::chrono::steady_clock::now()), options_(std::move(options)) {
  StationCoreConfig core;
  for (const auto& r : config.robots)
    core.robots.push_back({static_cast<std::uint8_t>(r.id), radio::load_key_file(r.key_file)});
  core.joystick_hold_s = config.joystick_hold_s;
  core.link_lost_s = config.link_lost_s;
  std::vector<RadioRoute> routes;
  if (config.radio == StationRadio::rn2903) {
    core.lora = radio::LoraAirtime{config.lora, radio::TxPolicy{}};
    core.timing = radio::lora_link_timing(config.lora, radio::TxPolicy{});
    RadioRoute route{options_.base_radio, {}};
    if (!route.transport) {
      serial_ = std::make_unique<SerialPort>();
      serial_->open({config.radio_device, config.radio_baud});
      radio::Rn2903DriverConfig driver_config;
      driver_config.lora = config.lora;
      auto driver = std::make_unique<radio::Rn2903Driver>(*serial_, driver_config);
      driver->start();
      route.transport = driver.get();
      transports_.push_back(std::move(driver));
    }
    for (std::size_t i = 0; i < config.robots.size(); ++i) route.robots.push_back(i);
    routes.push_back(route);
  } else {
    core.timing = wifi_link_timing();
    for (std::size_t i = 0; i < config.robots.size(); ++i) {
      const auto& r = config.robots[i];
      radio::UdpEndpointConfig udp;
      const auto bind = split(r.udp_bind);
      udp.bind_address = bind.host;
      udp.bind_port = bind.port;
      if (!r.udp_peer.empty()) {
        const auto peer = split(r.udp_peer);
        udp.peer_address = peer.host;
        udp.peer_port = peer.port;
      }
      auto transport = std::make_unique<radio::UdpTransport>(udp);
      routes.push_back({transport.get(), {i}});
      transports_.push_back(std::move(transport));
    }
  }
  if (!config.log_file.empty()) {
    log_file_ = std::make_unique<std::ofstream>(config.log_file, std::ios::app);
    if (!*log_file_)
      throw std::runtime_error(config.log_file + ": cannot open the log for writing");
  }
  station_ = std::make_unique<Station>(core, log_file_.get());
  auto clock = [this] { return now_s(); };
  // Over several UDP sockets each pass listens on each briefly; one LoRa radio listens longer.
  // In lock-step (no radio thread) a pass never waits: the caller's clock does not move meanwhile.
  const auto wait = !options_.radio_thread ? std::chrono::milliseconds(0)
                                           : std::chrono::milliseconds(routes.size() > 1 ? 2 : 5);
  loop_ = std::make_unique<RadioLoop>(*station_, mutex_, routes, clock, wait);
  WebConfig web;
  web.web_root = paths.web_root;
  web.vendor_dir = paths.vendor_dir;
  web.allow_viewers = config.allow_viewers;
  web.allowed_origins = config.allowed_origins;
  web.secure_cookie = !config.tls_cert_file.empty();  // the cookie never goes out in clear text
  app_ = std::make_unique<WebApp>(*station_, mutex_, std::move(users), web, clock);
  WebServerConfig server;
  const auto listen = split(config.listen);
  server.address = listen.host.empty() ? "127.0.0.1" : listen.host;
  server.port = listen.port;
  server.tls_cert_file = config.tls_cert_file;
  server.tls_key_file = config.tls_key_file;
  server_ = std::make_unique<WebServer>(*app_, server);
}

StationProcess::~StationProcess() {
  stop();
}

double StationProcess::now_s() const {
  if (options_.now_s) return options_.now_s();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - epoch_).count();
}

void StationProcess::start() {
  {
    std::lock_guard lock(mutex_);
    station_->note(now_s(), "station_start", {{"robots", station_->robot_count()}});
  }
  if (options_.radio_thread) loop_->start();
  server_->start();
}

unsigned short StationProcess::udp_port(std::size_t index) const {
  if (index >= transports_.size()) return 0;
  const auto* udp = dynamic_cast<const radio::UdpTransport*>(transports_[index].get());
  return udp ? udp->local_port() : 0;
}

void StationProcess::step_radio() {
  if (options_.radio_thread) throw std::logic_error("step_radio: the radio loop has its thread");
  loop_->step();
}

void StationProcess::stop() {
  if (server_) server_->stop();
  if (loop_) loop_->stop();
}

}  // namespace rb5::station
