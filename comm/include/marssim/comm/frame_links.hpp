#pragma once
// TCP client links to streams of wire frames — the sensor ports of `marssim
// serve` or `marssim replay`, or a real rover's — each cut into frames by a
// FrameStream, and to laser scanners over SCIP 2.0, each read by a
// ScipReader. Plain POSIX sockets and poll(), on the caller's thread: a
// receiver has nothing to do but wait for its links.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "marssim/comm/frame_stream.hpp"
#include "marssim/comm/scip_reader.hpp"

namespace marssim::comm {

/// Where a link connects. `name` says what it carries, for messages.
struct LinkAddress {
  std::string name;
  std::string host;  // an IPv4 address
  std::uint16_t port = 0;
  /// Set: the link is a laser's SCIP 2.0 port (scip_reader.hpp), whose scans
  /// become frames of this source; else it carries wire frames.
  std::optional<std::uint16_t> scip_source;
};
/// "HOST:PORT", with an IPv4 host; an InputError naming `what` and the text otherwise.
LinkAddress ParseLinkAddress(const std::string& what, const std::string& text);

/// How one link has fared.
struct LinkStats {
  bool open = false;
  std::uint64_t bytes = 0;
  FrameStreamCounts frames;         // of a SCIP link: frames are its scans, undecodable its bad replies
  std::size_t broke_off_bytes = 0;  // of a frame cut short when the link closed
};

class FrameLinks {
 public:
  using FrameSink = std::function<void(std::size_t link, Frame&&)>;
  using Log = std::function<void(const std::string&)>;
  /// `log`: one line per event worth a user's eye (a fault, a link that closes).
  FrameLinks(std::vector<LinkAddress> addresses, FrameSink on_frame, Log log);
  ~FrameLinks();
  FrameLinks(const FrameLinks&) = delete;
  FrameLinks& operator=(const FrameLinks&) = delete;

  /// Connects every link, trying again every 100 ms while it is refused, for
  /// at most `timeout_s`; an InputError naming the address that never answered.
  void Connect(double timeout_s);
  /// Hands on what has come, waiting for it at most `timeout_ms`; false once every link has closed.
  bool Poll(int timeout_ms);
  /// Closes every link that is still open.
  void CloseAll();

  std::size_t size() const { return links_.size(); }
  const LinkAddress& address(std::size_t link) const;
  LinkStats stats(std::size_t link) const;

 private:
  struct Link;
  void Close(Link& link, const std::string& why);
  std::vector<std::unique_ptr<Link>> links_;
  FrameSink on_frame_;
  Log log_;
};

}  // namespace marssim::comm
