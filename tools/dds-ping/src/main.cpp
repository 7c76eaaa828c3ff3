// dds-ping: round-trip latency between two processes over the project's DDS stack (Participant
// and its profile, the stream QoS, a listener waking the thread that takes, as every stage does),
// with no stage work in between. `dds-ping --role pong` echoes what `dds-ping --role ping` sends;
// ping reports, per payload size, one-way latency = round trip / 2 (p50, p90, p99, max, in us),
// the measure of eProsima's published latency tests, so the two stand side by side.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <vector>

#include "ScanPubSubTypes.h"
#include "reloc/app/logging.h"
#include "reloc/common/config_error.h"
#include "reloc/node/cli.h"
#include "reloc/node/endpoints.h"
#include "reloc/node/participant.h"
#include "reloc/node/shutdown.h"
#include "round_trips.h"

namespace reloc {
namespace {

using Clock = std::chrono::steady_clock;
constexpr const char* kPingTopic = "reloc/bench/ping";
constexpr const char* kPongTopic = "reloc/bench/pong";

struct PingOptions {
  CommonOptions common;
  std::string role;
  std::vector<std::size_t> sizes = {64, 512, 4096, 16384};
  int count = 2000;
  int warmup = 100;
  double timeout_s = 30.0;
  std::string json;
};

bool WaitMatched(const std::function<bool()>& matched, double timeout_s, dds::Wakeup& wakeup) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (!matched()) {
    if (ShutdownRequested() || Clock::now() > deadline) return false;
    wakeup.WaitFor(std::chrono::milliseconds(50));
  }
  return true;
}

int Pong(const PingOptions& options) {
  dds::Wakeup wakeup;
  dds::Participant participant(
      "dds-ping/pong", options.common.domain, DdsSettingsOf(options.common));
  dds::Reader<msg::ScanPubSubType> pings(participant, kPingTopic, dds::QosPreset::kStream, &wakeup);
  dds::Writer<msg::ScanPubSubType> pongs(participant, kPongTopic, dds::QosPreset::kStream);
  ShutdownCallback on_shutdown([&] { wakeup.Notify(); });
  if (!WaitMatched([&] { return pings.matched() > 0; }, options.timeout_s, wakeup)) {
    spdlog::error("no pinger within {:.0f} s", options.timeout_s);
    return 1;
  }
  std::uint64_t echoed = 0;
  std::vector<msg::Scan> samples;
  while (!ShutdownRequested() && pings.matched() > 0) {
    samples.clear();
    pings.Take(&samples);
    for (const auto& s : samples) {
      pongs.Write(s, [] { return !ShutdownRequested(); });
      ++echoed;
    }
    if (samples.empty()) wakeup.WaitFor(std::chrono::milliseconds(100));
  }
  spdlog::info("echoed {} samples", echoed);
  return 0;
}

int Ping(const PingOptions& options) {
  dds::Wakeup wakeup;
  dds::Participant participant(
      "dds-ping/ping", options.common.domain, DdsSettingsOf(options.common));
  dds::Writer<msg::ScanPubSubType> pings(participant, kPingTopic, dds::QosPreset::kStream);
  dds::Reader<msg::ScanPubSubType> pongs(participant, kPongTopic, dds::QosPreset::kStream, &wakeup);
  ShutdownCallback on_shutdown([&] { wakeup.Notify(); });
  if (!WaitMatched(
          [&] { return pings.matched() > 0 && pongs.matched() > 0; }, options.timeout_s, wakeup)) {
    spdlog::error("no ponger within {:.0f} s", options.timeout_s);
    return 1;
  }
  std::ostringstream json;
  json << "{\"profile\": \"" << DdsSettingsOf(options.common).profile_path << "\", \"sizes\": [";
  std::uint64_t seq = 0;
  std::vector<msg::Scan> got;
  std::cout << kRoundTripTableHeader;
  for (std::size_t k = 0; k < options.sizes.size(); ++k) {
    const std::size_t bytes = options.sizes[k];
    msg::Scan sample;
    sample.returns().resize(ReturnsFor(bytes));
    std::vector<double> one_way_us;
    for (int i = 0; i < options.warmup + options.count; ++i) {
      sample.header().seq(++seq);
      const auto t0 = Clock::now();
      if (!pings.Write(sample, [] { return !ShutdownRequested(); })) return 1;
      bool back = false;
      const auto deadline = t0 + std::chrono::seconds(5);
      while (!back) {
        got.clear();
        pongs.Take(&got);
        for (const auto& s : got) back = back || s.header().seq() == seq;
        if (back) break;
        if (ShutdownRequested() || Clock::now() > deadline) {
          spdlog::error("sample {} never came back", seq);
          return 1;
        }
        wakeup.WaitFor(std::chrono::milliseconds(100));
      }
      const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
      if (i >= options.warmup) one_way_us.push_back(us / 2);
    }
    ReportSize(bytes, one_way_us, k == 0, std::cout, json);
  }
  json << "]}\n";
  if (!options.json.empty()) std::ofstream(options.json) << json.str();
  return 0;
}

}  // namespace
}  // namespace reloc

int main(int argc, char** argv) {
  reloc::InstallShutdownHandler();
  CLI::App app{"dds-ping: round-trip latency of the project's DDS stack between two processes"};
  reloc::PingOptions options;
  app.add_option("--role", options.role, "ping (measures) or pong (echoes)")
      ->required()
      ->check(CLI::IsMember({"ping", "pong"}));
  app.add_option("--sizes", options.sizes, "Payload sizes in bytes (comma-separated)")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--count", options.count, "Round trips measured per size")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--warmup", options.warmup, "Round trips not measured, per size")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--timeout-s", options.timeout_s, "Give up when the peer is not there by then")
      ->capture_default_str();
  app.add_option("--json", options.json, "Also write the figures here");
  reloc::AddCommonOptions(app, options.common);
  return reloc::RunMain("dds-ping", app, argc, argv, [&] {
    reloc::SetupCommon("dds-ping", options.common);
    return options.role == "ping" ? reloc::Ping(options) : reloc::Pong(options);
  });
}
