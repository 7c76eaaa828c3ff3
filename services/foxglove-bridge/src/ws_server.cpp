#include "ws_server.h"

#include <spdlog/spdlog.h>

#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>
#include <websocketpp/base64/base64.hpp>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

namespace reloc::foxglove {
namespace {

using WsServer = websocketpp::server<websocketpp::config::asio>;
using Handle = websocketpp::connection_hdl;
using Json = nlohmann::json;

constexpr const char* kSubprotocol = "foxglove.websocket.v1";
constexpr std::uint8_t kMessageData = 0x01;
constexpr std::size_t kMaxQueuedBytes = 64u << 20;
// A client message larger than this closes its connection; up to it, one over
// max_client_message_bytes is read and answered with an error status.
constexpr std::size_t kMaxFrameBytes = 16u << 20;
constexpr int kSocketSendBuffer = 256 << 10;
enum StatusLevel { kInfo = 0, kWarning = 1, kError = 2 };

// A client: its subscriptions (subscription id -> channel id) and what it lost.
struct Client {
  std::map<std::uint32_t, std::uint32_t> subscriptions;
  std::uint64_t dropped = 0;
  std::string address;
};

void PutLe(std::string& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

}  // namespace

std::string Base64(const std::string& bytes) { return websocketpp::base64_encode(bytes); }

struct Server::Impl {
  explicit Impl(ServerOptions o) : options(std::move(o)) {}

  ServerOptions options;
  WsServer ws;
  std::thread thread;
  std::atomic<std::uint16_t> port{0};
  // Bytes handed to the server thread and not delivered yet: past kMaxQueuedBytes (the server
  // thread behind, which no client can cause: a full client is skipped), Publish drops.
  std::atomic<std::size_t> queued_bytes{0};

  // The server thread's own (connections, subscriptions, each channel's newest message).
  std::map<Handle, Client, std::owner_less<Handle>> clients;
  std::map<std::uint32_t, std::pair<std::uint64_t, std::shared_ptr<const std::string>>> latest;

  // Shared with the callers' threads.
  mutable std::mutex mutex;
  std::vector<ChannelInfo> channels;
  ServerCounters counters;

  Json ChannelJson(const ChannelInfo& c) const {
    return {{"id", c.id},
            {"topic", c.topic},
            {"encoding", c.encoding},
            {"schemaName", c.schema_name},
            {"schema", c.schema},
            {"schemaEncoding", c.schema_encoding}};
  }

  void SendText(const Handle& h, const Json& message) {
    websocketpp::lib::error_code ec;
    // Invalid UTF-8 (in an error text, say) is replaced, never thrown on the server's thread.
    ws.send(h,
            message.dump(-1, ' ', false, Json::error_handler_t::replace),
            websocketpp::frame::opcode::text,
            ec);
  }

  void Status(const Handle& h, int level, const std::string& message) {
    SendText(h, {{"op", "status"}, {"level", level}, {"message", message}});
  }

  void Refuse(const Handle& h, const std::string& why) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      ++counters.refused_requests;
    }
    Status(h, kError, why);
  }

  void OnOpen(const Handle& h) {
    Client client;
    websocketpp::lib::error_code ec;
    if (auto con = ws.get_con_from_hdl(h, ec)) client.address = con->get_remote_endpoint();
    spdlog::info("client {} connected", client.address);
    clients[h] = std::move(client);
    SendText(h,
             {{"op", "serverInfo"},
              {"name", options.name},
              {"capabilities", Json::array()},
              {"supportedEncodings", Json::array()},
              {"metadata", Json::object()}});
    Json advertise = {{"op", "advertise"}, {"channels", Json::array()}};
    {
      std::lock_guard<std::mutex> lock(mutex);
      ++counters.clients;
      ++counters.connected;
      for (const auto& c : channels) advertise["channels"].push_back(ChannelJson(c));
    }
    SendText(h, advertise);
  }

  void OnClose(const Handle& h) {
    const auto it = clients.find(h);
    if (it == clients.end()) return;
    std::lock_guard<std::mutex> lock(mutex);
    --counters.connected;
    spdlog::info("client {} left ({} messages dropped for it: its buffer was full)",
                 it->second.address,
                 it->second.dropped);
    clients.erase(it);
  }

  void OnMessage(const Handle& h, WsServer::message_ptr message) {
    auto client = clients.find(h);
    if (client == clients.end()) return;
    if (message->get_opcode() != websocketpp::frame::opcode::text) {
      return Refuse(h, "binary client messages are not supported (no clientPublish, services)");
    }
    const std::string& text = message->get_payload();
    if (text.size() > options.max_client_message_bytes) {
      return Refuse(h,
                    "client message of " + std::to_string(text.size()) +
                        " bytes refused (at most " +
                        std::to_string(options.max_client_message_bytes) + ")");
    }
    const Json request = Json::parse(text, nullptr, false);
    if (request.is_discarded() || !request.is_object()) {
      return Refuse(h, "client message is not a JSON object");
    }
    const auto op = request.find("op");
    if (op == request.end() || !op->is_string()) return Refuse(h, "client message without an op");
    try {
      if (*op == "subscribe") {
        Subscribe(h, client->second, request.at("subscriptions"));
      } else if (*op == "unsubscribe") {
        Unsubscribe(h, client->second, request.at("subscriptionIds"));
      } else {
        Refuse(h, "unsupported op \"" + op->get<std::string>() + "\"");
      }
    } catch (const Json::exception& e) {
      Refuse(h, "malformed " + op->get<std::string>() + ": " + e.what());
    }
  }

  void Subscribe(const Handle& h, Client& client, const Json& list) {
    if (!list.is_array()) return Refuse(h, "subscribe: subscriptions is not an array");
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& s : list) {
      const auto id = s.at("id").get<std::uint32_t>();
      const auto channel = s.at("channelId").get<std::uint32_t>();
      if (channel == 0 || channel > channels.size()) {
        ++counters.refused_requests;
        Status(h, kError, "subscribe: no channel " + std::to_string(channel));
        continue;
      }
      if (client.subscriptions.count(id) > 0) {
        ++counters.refused_requests;
        Status(h, kError, "subscribe: subscription " + std::to_string(id) + " exists");
        continue;
      }
      client.subscriptions[id] = channel;
      // The channel's newest message at once: a viewer that connects mid-run sees the global
      // map (sent once a run) and the latest poses without waiting.
      const auto last = latest.find(channel);
      if (last != latest.end()) Send(h, client, id, last->second.first, *last->second.second);
    }
  }

  // One message to one subscription, unless the client's buffer is full (then counted).
  bool Send(const Handle& h,
            Client& client,
            std::uint32_t subscription,
            std::uint64_t timestamp,
            const std::string& data) {
    websocketpp::lib::error_code ec;
    auto con = ws.get_con_from_hdl(h, ec);
    if (!con) return false;
    if (con->get_buffered_amount() + data.size() > options.client_buffer_bytes) {
      ++client.dropped;
      return false;
    }
    std::string frame;
    frame.reserve(13 + data.size());
    frame.push_back(static_cast<char>(kMessageData));
    PutLe(frame, subscription, 4);
    PutLe(frame, timestamp, 8);
    frame += data;
    con->send(frame, websocketpp::frame::opcode::binary);
    return true;
  }

  void Unsubscribe(const Handle& h, Client& client, const Json& list) {
    if (!list.is_array()) return Refuse(h, "unsubscribe: subscriptionIds is not an array");
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& s : list) {
      const auto it = client.subscriptions.find(s.get<std::uint32_t>());
      if (it == client.subscriptions.end()) continue;
      client.subscriptions.erase(it);
    }
  }

  // On the server thread: to every subscriber of `channel` whose buffer has room.
  void Deliver(std::uint32_t channel,
               std::uint64_t timestamp,
               const std::shared_ptr<const std::string>& data) {
    latest[channel] = {timestamp, data};
    std::uint64_t sent = 0, dropped = 0;
    for (auto& [h, client] : clients) {
      for (const auto& [sub, ch] : client.subscriptions) {
        if (ch != channel) continue;
        if (Send(h, client, sub, timestamp, *data)) {
          ++sent;
        } else {
          ++dropped;
        }
      }
    }
    std::lock_guard<std::mutex> lock(mutex);
    counters.sent += sent;
    counters.dropped += dropped;
  }
};

Server::Server(ServerOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {
  auto& ws = impl_->ws;
  ws.clear_access_channels(websocketpp::log::alevel::all);
  ws.clear_error_channels(websocketpp::log::elevel::all);
  ws.init_asio();
  ws.set_reuse_addr(true);
  // Larger messages than this close the connection (1009); up to it, OnMessage answers.
  ws.set_max_message_size(kMaxFrameBytes);
  ws.set_validate_handler([this](Handle h) {
    websocketpp::lib::error_code ec;
    auto con = impl_->ws.get_con_from_hdl(h, ec);
    if (!con) return false;
    for (const auto& p : con->get_requested_subprotocols()) {
      if (p == kSubprotocol) {
        con->select_subprotocol(kSubprotocol);
        return true;
      }
    }
    spdlog::warn("refused a client that does not speak {}", kSubprotocol);
    return false;
  });
  // A small kernel send buffer per client: what a stalled client holds beyond the bounded
  // buffer above stays small too, and a stall shows in that buffer at once.
  ws.set_socket_init_handler([](Handle, websocketpp::lib::asio::ip::tcp::socket& socket) {
    websocketpp::lib::asio::error_code ec;
    socket.set_option(websocketpp::lib::asio::socket_base::send_buffer_size(kSocketSendBuffer), ec);
    socket.set_option(websocketpp::lib::asio::ip::tcp::no_delay(true), ec);
  });
  ws.set_open_handler([this](Handle h) { impl_->OnOpen(h); });
  ws.set_close_handler([this](Handle h) { impl_->OnClose(h); });
  ws.set_fail_handler([this](Handle h) { impl_->OnClose(h); });
  ws.set_message_handler(
      [this](Handle h, WsServer::message_ptr m) { impl_->OnMessage(h, std::move(m)); });
}

Server::~Server() { Stop(); }

void Server::Start() {
  auto& ws = impl_->ws;
  websocketpp::lib::asio::error_code aec;
  const auto address = websocketpp::lib::asio::ip::make_address(impl_->options.bind, aec);
  if (aec) throw std::runtime_error("--bind " + impl_->options.bind + ": " + aec.message());
  websocketpp::lib::error_code ec;
  ws.listen(websocketpp::lib::asio::ip::tcp::endpoint(address, impl_->options.port), ec);
  if (ec) {
    throw std::runtime_error("cannot listen on " + impl_->options.bind + ":" +
                             std::to_string(impl_->options.port) + ": " + ec.message());
  }
  impl_->port = ws.get_local_endpoint(aec).port();
  ws.start_accept(ec);
  if (ec) throw std::runtime_error("cannot accept: " + ec.message());
  impl_->thread = std::thread([this] { impl_->ws.run(); });
}

void Server::Stop() {
  if (!impl_->thread.joinable()) return;
  websocketpp::lib::asio::post(impl_->ws.get_io_service(), [this] {
    websocketpp::lib::error_code ec;
    impl_->ws.stop_listening(ec);
    for (auto& [h, client] : impl_->clients) {
      impl_->ws.close(h, websocketpp::close::status::going_away, "bridge stopping", ec);
    }
  });
  // Closing handshakes get a moment, then the loop stops whatever is left.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  impl_->ws.stop();
  impl_->thread.join();
}

std::uint16_t Server::port() const { return impl_->port; }

std::uint32_t Server::Advertise(ChannelInfo channel) {
  Json message;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    channel.id = static_cast<std::uint32_t>(impl_->channels.size() + 1);
    impl_->channels.push_back(channel);
    message = {{"op", "advertise"}, {"channels", Json::array({impl_->ChannelJson(channel)})}};
  }
  if (impl_->thread.joinable()) {
    websocketpp::lib::asio::post(impl_->ws.get_io_service(), [this, message] {
      for (auto& [h, client] : impl_->clients) impl_->SendText(h, message);
    });
  }
  return channel.id;
}

void Server::Publish(std::uint32_t channel, std::uint64_t timestamp_ns, std::string data) {
  if (!impl_->thread.joinable()) return;
  const std::size_t size = data.size();
  if (impl_->queued_bytes.fetch_add(size) + size > kMaxQueuedBytes) {
    impl_->queued_bytes -= size;
    std::lock_guard<std::mutex> lock(impl_->mutex);
    ++impl_->counters.dropped;
    return;
  }
  auto shared = std::make_shared<const std::string>(std::move(data));
  websocketpp::lib::asio::post(impl_->ws.get_io_service(), [this, channel, timestamp_ns, shared] {
    impl_->Deliver(channel, timestamp_ns, shared);
    impl_->queued_bytes -= shared->size();
  });
}

ServerCounters Server::counters() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->counters;
}

}  // namespace reloc::foxglove
