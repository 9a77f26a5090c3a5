#include "radio/udp_transport.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace rb5::radio {
namespace {

// IPv4 only: the robot's Wi-Fi and the tests' loopback.
sockaddr_in make_address(const std::string& address, unsigned short port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  if (::inet_pton(AF_INET, address.c_str(), &a.sin_addr) != 1)
    throw std::runtime_error("bad IPv4 address '" + address + "'");
  return a;
}

}  // namespace

struct UdpTransport::Impl {
  int fd = -1;
  std::optional<sockaddr_in> peer;
  std::optional<sockaddr_in> last_sender;  ///< of the datagram receive() returned last
  ~Impl() {
    if (fd >= 0) ::close(fd);
  }
};

UdpTransport::UdpTransport(const UdpEndpointConfig& config) : impl_(std::make_unique<Impl>()) {
  const sockaddr_in local = make_address(config.bind_address, config.bind_port);
  impl_->fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (impl_->fd < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  if (::bind(impl_->fd, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0)
    throw std::runtime_error("cannot bind UDP " + config.bind_address + ":" +
                             std::to_string(config.bind_port) + ": " + std::strerror(errno));
  if (config.peer_port != 0) set_peer(config.peer_address, config.peer_port);
}

UdpTransport::~UdpTransport() = default;

unsigned short UdpTransport::local_port() const {
  sockaddr_in a{};
  socklen_t length = sizeof a;
  ::getsockname(impl_->fd, reinterpret_cast<sockaddr*>(&a), &length);
  return ntohs(a.sin_port);
}

void UdpTransport::set_peer(const std::string& address, unsigned short port) {
  impl_->peer = make_address(address, port);
}

bool UdpTransport::send(std::span<const std::uint8_t> frame) {
  if (!impl_->peer) return false;
  const ssize_t n = ::sendto(impl_->fd, frame.data(), frame.size(), 0,
                             reinterpret_cast<const sockaddr*>(&*impl_->peer), sizeof(sockaddr_in));
  return n == static_cast<ssize_t>(frame.size());
}

std::optional<ReceivedFrame> UdpTransport::receive(std::chrono::milliseconds timeout) {
  pollfd p{impl_->fd, POLLIN, 0};
  if (::poll(&p, 1, static_cast<int>(std::max<long long>(0, timeout.count()))) <= 0)
    return std::nullopt;
  std::array<std::uint8_t, 512> buffer{};
  sockaddr_in sender{};
  socklen_t length = sizeof sender;
  const ssize_t n = ::recvfrom(impl_->fd, buffer.data(), buffer.size(), MSG_DONTWAIT,
                               reinterpret_cast<sockaddr*>(&sender), &length);
  if (n < 0) return std::nullopt;
  impl_->last_sender = sender;  // the peer only once the link says the frame was authentic
  return ReceivedFrame{{buffer.begin(), buffer.begin() + n}, {}, {}};
}

}  // namespace rb5::radio

namespace rb5::radio {

void UdpTransport::frame_authenticated() {
  if (impl_->last_sender) impl_->peer = impl_->last_sender;
}

std::string UdpTransport::peer() const {
  if (!impl_->peer) return {};
  char text[INET_ADDRSTRLEN] = {};
  ::inet_ntop(AF_INET, &impl_->peer->sin_addr, text, sizeof text);
  return std::string(text) + ":" + std::to_string(ntohs(impl_->peer->sin_port));
}

}  // namespace rb5::radio
