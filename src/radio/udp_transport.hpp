// The same frames over UDP, for Wi-Fi: one datagram = one frame, bound to a local address and
// sending to a peer. POSIX sockets (IPv4), synchronous with a receive timeout. Frames are
// authenticated end to end, so UDP adds no trust of its own: replies go only to the address of
// the last authentic frame (frame_authenticated()), never to whoever sent a datagram.
#pragma once

#include <memory>
#include <string>

#include "radio/frame_transport.hpp"

namespace rb5::radio {

struct UdpEndpointConfig {
  std::string bind_address = "127.0.0.1";
  unsigned short bind_port = 0;  ///< 0: any free port (see local_port())
  std::string peer_address = "127.0.0.1";
  unsigned short peer_port = 0;  ///< 0: no peer until the first authentic frame
};

class UdpTransport : public FrameTransport {
 public:
  explicit UdpTransport(const UdpEndpointConfig& config);
  ~UdpTransport() override;
  UdpTransport(const UdpTransport&) = delete;
  UdpTransport& operator=(const UdpTransport&) = delete;

  unsigned short local_port() const;
  void set_peer(const std::string& address, unsigned short port);
  bool send(std::span<const std::uint8_t> frame) override;
  std::optional<ReceivedFrame> receive(std::chrono::milliseconds timeout) override;
  /// The last received datagram was authentic: its sender becomes the peer.
  void frame_authenticated() override;
  /// "address:port" of the peer, empty when there is none yet.
  std::string peer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rb5::radio
