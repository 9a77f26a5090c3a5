#include "radio/rn2903_emulator_host.hpp"

#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace rb5::radio {

Rn2903EmulatorHost::Rn2903EmulatorHost(int node_count, ChannelConfig channel,
                                       Rn2903EmulatorConfig module, const Clock& clock)
    : channel_(channel, node_count), clock_(clock), epoch_(clock.now()) {
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0)
    throw std::runtime_error(std::string("RN2903 emulator host: eventfd failed: ") +
                             std::strerror(errno));
  for (int i = 0; i < node_count; ++i) {
    auto node = std::make_unique<Node>();
    node->pty = std::make_unique<PseudoTerminal>();
    node->module = Rn2903Emulator(module);
    nodes_.push_back(std::move(node));
  }
}

Rn2903EmulatorHost::~Rn2903EmulatorHost() {
  stop();
  ::close(wake_fd_);
}

bool Rn2903EmulatorHost::catch_up(std::chrono::milliseconds wall_limit) {
  const Clock::time_point target = clock_.now();
  const std::uint64_t one = 1;
  if (::write(wake_fd_, &one, sizeof one) < 0) {
    // EAGAIN only (the counter is full): the host is awake anyway.
  }
  std::unique_lock lock(pass_mutex_);
  return pass_done_.wait_for(lock, wall_limit,
                             [&] { return passed_until_ >= target || !running_; });
}

void Rn2903EmulatorHost::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] { run(); });
}

void Rn2903EmulatorHost::stop() {
  if (!running_.exchange(false)) return;
  if (thread_.joinable()) thread_.join();
  pass_done_.notify_all();
  for (auto& node : nodes_) {
    if (node->holding_clock) clock_.release();
    node->holding_clock = false;
  }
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

void Rn2903EmulatorHost::write_own_lines(Node& node, const std::vector<std::string>& lines) {
  if (lines.empty()) return;
  write_lines(node, lines);
  if (!node.holding_clock) {
    node.holding_clock = true;
    clock_.hold();
  }
}

void Rn2903EmulatorHost::run() {
  std::vector<pollfd> fds(nodes_.size() + 1);
  std::array<std::uint8_t, 1024> buffer{};
  while (running_) {
    for (std::size_t i = 0; i < nodes_.size(); ++i)
      fds[i] = {nodes_[i]->pty->master_fd(), POLLIN, 0};
    fds.back() = {wake_fd_, POLLIN, 0};
    // 1 ms granularity: a fraction of the shortest frame (SF7/500, about 10 ms).
    ::poll(fds.data(), fds.size(), 1);
    if (fds.back().revents & POLLIN) {
      std::uint64_t count = 0;
      if (::read(wake_fd_, &count, sizeof count) < 0) {
        // EAGAIN: already read
      }
    }
    // The clock's time before this pass: everything due by then is handled in it.
    const Clock::time_point pass_time = clock_.now();
    std::lock_guard lock(mutex_);
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      Node& node = *nodes_[i];
      if (fds[i].revents & POLLIN) {
        const std::size_t n = node.pty->read_master(buffer, std::chrono::milliseconds(0));
        if (n > 0 && node.holding_clock) {
          node.holding_clock = false;  // the driver answered the module's line
          clock_.release();
        }
        auto out = node.module.on_bytes(
            std::string_view(reinterpret_cast<const char*>(buffer.data()), n), now_ms());
        write_lines(node, out.lines);
        if (out.transmit) channel_.transmit(static_cast<int>(i), *out.transmit);
      }
      write_own_lines(node, node.module.update(now_ms()));
    }
    for (const Delivery& d : channel_.due(now_ms())) {
      Node& node = *nodes_.at(static_cast<std::size_t>(d.to_node));
      write_own_lines(node, node.module.on_air_frame(d.frame, d.rssi_dbm, d.snr_db, now_ms()));
    }
    {
      std::lock_guard pass_lock(pass_mutex_);
      passed_until_ = pass_time;
    }
    pass_done_.notify_all();
  }
}

}  // namespace rb5::radio
