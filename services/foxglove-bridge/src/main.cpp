// foxglove-bridge: a run, live, in Foxglove. A plain DDS subscriber of the pipeline's topics
// (not a lockstep consumer: it joins and leaves a running pipeline freely, and the pipeline never
// waits for it) and a server of the Foxglove WebSocket protocol (ws_server.h): it advertises
// every topic of the pipeline (CDR with its IDL schema, as the DDS wire carries it) and the
// visualization channels of reloc/viz/scene.h (Foxglove's schemas: the maps, the poses and paths,
// the hypotheses), and streams them to the clients that subscribe. Binds 127.0.0.1 by default.
#include <spdlog/spdlog.h>

#include <chrono>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "reloc/node/cli.h"
#include "reloc/node/endpoints.h"
#include "reloc/node/health.h"
#include "reloc/node/idl_schema.h"
#include "reloc/node/live_scene.h"
#include "reloc/node/participant.h"
#include "reloc/node/recording.h"
#include "reloc/node/sample_file.h"
#include "reloc/node/shutdown.h"
#include "reloc/node/topics.h"
#include "reloc/node/wakeup.h"
#include "reloc/viz/scene.h"
#include "ws_server.h"

namespace reloc {
namespace {

struct BridgeOptions {
  CommonOptions common;
  foxglove::ServerOptions server;
  std::string name = "foxglove-bridge";
  std::size_t client_buffer_mib = 8;
  double timeout_s = 0.0;
  bool no_viz = false;
};

// The CDR of a sample, as the wire carries it (encapsulation header, then CDR).
template <class PubSubType>
std::string Serialize(const typename PubSubType::type& sample) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload;
  if (!dds::SerializeSample<PubSubType>(sample, &payload)) return {};
  return std::string(reinterpret_cast<const char*>(payload.data), payload.length);
}

std::uint64_t Nanoseconds(std::int64_t stamp_ns) {
  return static_cast<std::uint64_t>(std::max<std::int64_t>(stamp_ns, 0));
}

class Bridge {
 public:
  explicit Bridge(const BridgeOptions& o)
      : options_(o),
        server_(o.server),
        participant_("foxglove-bridge/" + o.name, o.common.domain, DdsSettingsOf(o.common)),
        run_info_(participant_, topics::kRunInfo, dds::QosPreset::kLatched, &wakeup_),
        global_map_(participant_, topics::kGlobalMap, dds::QosPreset::kLatched, &wakeup_),
        odometry_(participant_, topics::kOdometry, dds::QosPreset::kStream, &wakeup_),
        scan_(participant_, topics::kScan, dds::QosPreset::kStream, &wakeup_),
        ground_truth_(participant_, topics::kGroundTruth, dds::QosPreset::kStream, &wakeup_),
        features_(participant_, topics::kFeatures, dds::QosPreset::kStream, &wakeup_),
        local_map_(participant_, topics::kLocalMap, dds::QosPreset::kStream, &wakeup_),
        estimate_(participant_, topics::kEstimate, dds::QosPreset::kStream, &wakeup_),
        live_(participant_, "foxglove-bridge/" + o.name, !o.no_viz),
        on_shutdown_([this] { wakeup_.Notify(); }) {
    for (const auto tag : {dds::kTagRunInfo,
                           dds::kTagGlobalMapPart,
                           dds::kTagOdometry,
                           dds::kTagScan,
                           dds::kTagGroundTruth,
                           dds::kTagFeatures,
                           dds::kTagLocalMap,
                           dds::kTagEstimate}) {
      const auto* t = dds::RecordedTopicOf(tag);
      topic_channels_[tag] =
          server_.Advertise({0, t->topic, "cdr", t->type, dds::IdlSchema(t->idl_file), "omgidl"});
    }
  }

  int Run() {
    server_.Start();
    spdlog::info(
        "serving the Foxglove WebSocket protocol on ws://{}:{} (open it in Foxglove: "
        "Open connection, Foxglove WebSocket)",
        options_.server.bind,
        server_.port());
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::seconds>(
                                               std::chrono::duration<double>(options_.timeout_s));
    while (!ShutdownRequested() &&
           (options_.timeout_s <= 0 || std::chrono::steady_clock::now() < deadline)) {
      Poll();
      Heartbeat();
      wakeup_.WaitFor(std::chrono::milliseconds(200));
    }
    const auto c = server_.counters();
    spdlog::info(
        "done: {} samples bridged, {} visualization messages; {} clients served, {} "
        "messages sent, {} dropped for clients whose buffer was full, {} client "
        "requests refused",
        samples_,
        viz_messages_,
        c.clients,
        c.sent,
        c.dropped,
        c.refused_requests);
    server_.Stop();
    return 0;
  }

 private:
  template <class PubSubType, class Handle>
  void TakeAll(dds::Reader<PubSubType>& reader, dds::RecordingTag tag, Handle handle) {
    std::vector<typename PubSubType::type> samples;
    reader.Take(&samples);
    for (const auto& s : samples) {
      ++samples_;
      server_.Publish(
          topic_channels_[tag], Nanoseconds(s.header().stamp_ns()), Serialize<PubSubType>(s));
      handle(s);
    }
  }

  void Poll() {
    TakeAll(run_info_, dds::kTagRunInfo, [this](const msg::RunInfo& info) {
      if (info.header().run_id() != run_id_) {
        run_id_ = info.header().run_id();
        live_.Reset();
        spdlog::info("run {:016x} ('{}', {} viewpoints)",
                     run_id_,
                     info.scenario_name(),
                     info.viewpoint_count());
      }
    });
    TakeAll(global_map_, dds::kTagGlobalMapPart, [this](const msg::GlobalMapPart& part) {
      Show(live_.OnMapPart(part));
    });
    TakeAll(odometry_, dds::kTagOdometry, [](const msg::Odometry&) {});
    TakeAll(scan_, dds::kTagScan, [](const msg::Scan&) {});
    TakeAll(features_, dds::kTagFeatures, [](const msg::Features&) {});
    TakeAll(ground_truth_, dds::kTagGroundTruth, [this](const msg::GroundTruth& t) {
      Show(live_.OnTruth(t));
    });
    TakeAll(local_map_, dds::kTagLocalMap, [this](const msg::LocalMap& m) {
      live_.OnLocalMap(m);  // joined mid-run: asks SEIF for a whole one
    });
    TakeAll(estimate_, dds::kTagEstimate, [this](const msg::Estimate& e) {
      Show(live_.OnEstimate(e));
    });
  }

  // Sends visualization messages, advertising each topic the first time it comes.
  void Show(const std::vector<viz::VizMessage>& messages) {
    for (const auto& m : messages) {
      auto channel = viz_channels_.find(m.topic);
      if (channel == viz_channels_.end()) {
        channel = viz_channels_
                      .emplace(m.topic,
                               server_.Advertise({0,
                                                  m.topic,
                                                  "protobuf",
                                                  m.schema->full_name(),
                                                  foxglove::Base64(viz::DescriptorSet(m.schema)),
                                                  "protobuf"}))
                      .first;
      }
      ++viz_messages_;
      server_.Publish(channel->second, Nanoseconds(m.stamp_ns), m.bytes);
    }
  }

  const BridgeOptions& options_;
  foxglove::Server server_;
  dds::Wakeup wakeup_;
  dds::Participant participant_;
  dds::Reader<msg::RunInfoPubSubType> run_info_;
  dds::Reader<msg::GlobalMapPartPubSubType> global_map_;
  dds::Reader<msg::OdometryPubSubType> odometry_;
  dds::Reader<msg::ScanPubSubType> scan_;
  dds::Reader<msg::GroundTruthPubSubType> ground_truth_;
  dds::Reader<msg::FeaturesPubSubType> features_;
  dds::Reader<msg::LocalMapPubSubType> local_map_;
  dds::Reader<msg::EstimatePubSubType> estimate_;
  dds::LiveScene live_;  // the local maps, the global map, the visualization
  ShutdownCallback on_shutdown_;
  std::map<dds::RecordingTag, std::uint32_t> topic_channels_;
  std::map<std::string, std::uint32_t> viz_channels_;
  std::uint64_t run_id_ = 0;
  std::uint64_t samples_ = 0;
  std::uint64_t viz_messages_ = 0;
};

}  // namespace
}  // namespace reloc

int main(int argc, char** argv) {
  reloc::InstallShutdownHandler();
  CLI::App app{
      "foxglove-bridge: the pipeline's topics and a run's visualization, live, over the "
      "Foxglove WebSocket protocol"};
  reloc::BridgeOptions options;
  app.add_option("--bind",
                 options.server.bind,
                 "Address to listen on (another than 127.0.0.1 "
                 "serves other hosts: opt in)")
      ->capture_default_str();
  app.add_option("--port", options.server.port, "TCP port (0: any free one, logged)")
      ->capture_default_str();
  app.add_option("--client-buffer-mib",
                 options.client_buffer_mib,
                 "A client's send buffer; messages beyond it are dropped for that client")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1024}))
      ->capture_default_str();
  app.add_option("--name", options.name, "Participant name")->capture_default_str();
  app.add_flag("--no-viz", options.no_viz, "Only the pipeline's topics, no visualization channels");
  app.add_option("--timeout-s", options.timeout_s, "Stop after this long (0: at a signal)")
      ->check(CLI::NonNegativeNumber);
  reloc::AddCommonOptions(app, options.common);
  return reloc::RunMain("foxglove-bridge", app, argc, argv, [&] {
    reloc::SetupCommon("foxglove-bridge", options.common);
    options.server.client_buffer_bytes = options.client_buffer_mib << 20;
    reloc::Bridge bridge(options);
    return bridge.Run();
  });
}
