#include "radio/rn2903_emulator_host.hpp"

#include <poll.h>

#include <array>

namespace rb5::radio {

Rn2903EmulatorHost::Rn2903EmulatorHost(int node_count, ChannelConfig channel,
                                       Rn2903EmulatorConfig module, const Clock& clock)
    : channel_(channel, node_count), clock_(clock), epoch_(clock.now()) {
  for (int i = 0; i < node_count; ++i) {
    auto node = std::make_unique<Node>();
    node->pty = std::make_unique<PseudoTerminal>();
    node->module = Rn2903Emulator(module);
    nodes_.push_back(std::move(node));
  }
}

Rn2903EmulatorHost::~Rn2903EmulatorHost() {
  stop();
}

void Rn2903EmulatorHost::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] { run(); });
}

void Rn2903EmulatorHost::stop() {
  if (!running_.exchange(false)) return;
  if (thread_.joinable()) thread_.join();
}

const std::string& Rn2903EmulatorHost::slave_path(int node) const {
  return nodes_.at(static_cast<std::size_t>(node))->pty->slave_path();
}

void Rn2903EmulatorHost::create_link(int node, const std::string& link_path) {
  nodes_.at(static_cast<std::size_t>(node))->pty->create_link(link_path);
}

void Rn2903EmulatorHost::with_module(int node, const std::function<void(Rn2903Emulator&)>& fn) {
  std::lock_guard lock(mutex_);
  fn(nodes_.at(static_cast<std::size_t>(node))->module);
}

void Rn2903EmulatorHost::with_channel(const std::function<void(SimulatedChannel&)>& fn) {
  std::lock_guard lock(mutex_);
  fn(channel_);
}

double Rn2903EmulatorHost::now_ms() const {
  return std::chrono::duration<double, std::milli>(clock_.now() - epoch_).count();
}

void Rn2903EmulatorHost::write_lines(Node& node, const std::vector<std::string>& lines) {
  for (const auto& line : lines) {
    const std::string framed = line + "\r\n";
    node.pty->write_master(
        std::span(reinterpret_cast<const std::uint8_t*>(framed.data()), framed.size()));
  }
}

void Rn2903EmulatorHost::run() {
  std::vector<pollfd> fds(nodes_.size());
  std::array<std::uint8_t, 1024> buffer{};
  while (running_) {
    for (std::size_t i = 0; i < nodes_.size(); ++i)
      fds[i] = {nodes_[i]->pty->master_fd(), POLLIN, 0};
    // 1 ms granularity: a fraction of the shortest frame (SF7/500, about 10 ms).
    ::poll(fds.data(), fds.size(), 1);
    std::lock_guard lock(mutex_);
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      Node& node = *nodes_[i];
      if (fds[i].revents & POLLIN) {
        const std::size_t n = node.pty->read_master(buffer, std::chrono::milliseconds(0));
        auto out = node.module.on_bytes(
            std::string_view(reinterpret_cast<const char*>(buffer.data()), n), now_ms());
        write_lines(node, out.lines);
        if (out.transmit) channel_.transmit(static_cast<int>(i), *out.transmit);
      }
      write_lines(node, node.module.update(now_ms()));
    }
    for (const Delivery& d : channel_.due(now_ms())) {
      Node& node = *nodes_.at(static_cast<std::size_t>(d.to_node));
      write_lines(node, node.module.on_air_frame(d.frame, d.rssi_dbm, d.snr_db, now_ms()));
    }
  }
}

}  // namespace rb5::radio
