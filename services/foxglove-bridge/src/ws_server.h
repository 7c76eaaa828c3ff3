#pragma once
// A server of the Foxglove WebSocket protocol (subprotocol foxglove.websocket.v1; the protocol's
// reference implementation is @foxglove/ws-protocol, which the tests use as the client): it
// advertises channels, takes clients' subscriptions and sends them the messages of the channels
// they subscribed to. No DDS: the bridge (bridge.h) feeds it.
//
// Each client has a bounded send buffer: a message that would take a client's buffered bytes
// past `client_buffer_bytes` is dropped for that client (counted), so a slow or stalled client
// loses messages and never holds up the caller. A client message that is not valid (not JSON, an
// unknown op, a field missing, binary data, more than `max_client_message_bytes`) is answered
// with a status message and dropped; the connection stays open. All of a connection's state lives
// on the server's own thread; Publish and Advertise may be called from any thread.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace reloc::foxglove {

struct ChannelInfo {
  std::uint32_t id = 0;  // set by Advertise
  std::string topic;
  std::string encoding;         // "cdr", "protobuf"
  std::string schema_name;      // "reloc::msg::Scan", "foxglove.PointCloud"
  std::string schema;           // the IDL text; a protobuf FileDescriptorSet base64-encoded
  std::string schema_encoding;  // "omgidl", "protobuf"
};

struct ServerOptions {
  std::string name = "reloc foxglove-bridge";
  std::string bind = "127.0.0.1";
  std::uint16_t port = 8765;  // 0: any free port (port() tells which)
  std::size_t client_buffer_bytes = 8u << 20;
  std::size_t max_client_message_bytes = 64u << 10;
};

struct ServerCounters {
  std::uint64_t clients = 0;           // ever connected
  std::uint64_t connected = 0;         // now
  std::uint64_t sent = 0;              // messages sent, over every client
  std::uint64_t dropped = 0;           // messages dropped for a client whose buffer was full
  std::uint64_t refused_requests = 0;  // client messages answered with an error status
};

class Server {
 public:
  explicit Server(ServerOptions options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Listens and serves on a thread of its own; throws std::runtime_error when it cannot listen.
  void Start();
  void Stop();
  std::uint16_t port() const;

  // Adds a channel (to every client connected now and later); returns its id.
  std::uint32_t Advertise(ChannelInfo channel);
  // Sends `data` to every client subscribed to the channel, with its timestamp (ns); it stays the
  // channel's newest message, which a client that subscribes later gets at once.
  void Publish(std::uint32_t channel, std::uint64_t timestamp_ns, std::string data);
  ServerCounters counters() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// RFC 4648 base64, the protocol's encoding of binary schemas (websocketpp's).
std::string Base64(const std::string& bytes);

}  // namespace reloc::foxglove
