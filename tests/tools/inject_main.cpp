// reloc-inject: a scripted fake sensor source for the multi-process bad-input tests. It publishes
// run_info, odometry and scan samples exactly as a script says (malformed ones included), waits
// for a consumer's acknowledgements or features where the script says so, and writes a JSON
// summary of the features and acks it received.
//
// Script, one command per line ('#' comments):
//   run RUN_ID VIEWPOINTS                      publish run_info (latched); later lines use RUN_ID
//   odometry SEQ DX DY DTHETA [run=ID]         stamp = SEQ * 0.5 s
//   scan SEQ [run=ID] [R:B ...]                R and B may be nan, inf, -inf or negative
//   features SEQ [run=ID] [R:B ...]            as the detector would publish them (for seif)
//   wait-ack NAME SEQ                          until NAME acknowledged SEQ (or later)
//   wait-features SEQ                          until features of SEQ arrived
//   wait-local-map SEQ                         until a local map of SEQ arrived
//   global-map [run=ID] MINX MINY MAXX MAXY [X:Y ...]   the mapped area and its landmarks (latched)
//   local-map SEQ [run=ID] [ID:X:Y ...]        as seif would publish it; all listed ids observed
//   wait-estimate NAME SEQ                     until relocator NAME's estimate of SEQ arrived
#include <chrono>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "AckPubSubTypes.h"
#include "EstimatePubSubTypes.h"
#include "FeaturesPubSubTypes.h"
#include "GlobalMapPubSubTypes.h"
#include "LocalMapPubSubTypes.h"
#include "OdometryPubSubTypes.h"
#include "RunInfoPubSubTypes.h"
#include "ScanPubSubTypes.h"
#include "reloc/node/cli.h"
#include "reloc/node/endpoints.h"
#include "reloc/node/logging.h"
#include "reloc/node/shutdown.h"
#include "reloc/node/topics.h"

namespace {

namespace dds = reloc::dds;
namespace msg = reloc::msg;
namespace topics = reloc::topics;
using reloc::CommonOptions;
using reloc::ShutdownRequested;
using Clock = std::chrono::steady_clock;

class Injector {
 public:
  Injector(const CommonOptions& common, double timeout_s)
      : participant_("reloc-inject", common.domain, DdsSettingsOf(common)),
        run_info_(participant_, topics::kRunInfo, dds::QosPreset::kLatched),
        odometry_(participant_, topics::kOdometry, dds::QosPreset::kStream),
        scan_(participant_, topics::kScan, dds::QosPreset::kStream),
        features_(participant_, topics::kFeatures, dds::QosPreset::kStream, &wakeup_),
        features_out_(participant_, topics::kFeatures, dds::QosPreset::kStream),
        local_map_(participant_, topics::kLocalMap, dds::QosPreset::kStream, &wakeup_),
        acks_(participant_, topics::kAck, dds::QosPreset::kStream, &wakeup_),
        global_map_out_(participant_, topics::kGlobalMap, dds::QosPreset::kLatched),
        local_map_out_(participant_, topics::kLocalMap, dds::QosPreset::kStream),
        estimates_(participant_, topics::kEstimate, dds::QosPreset::kStream, &wakeup_),
        timeout_(
            std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s))) {
  }

  // Runs one script line; false (with a message) when a wait timed out or the line is malformed.
  bool Execute(const std::string& line, int number) {
    std::istringstream in(line);
    std::string command;
    if (!(in >> command) || command[0] == '#') return true;
    if (command == "run") {
      in >> run_id_ >> viewpoints_;
      acked_.clear();  // waits and the summary are about the newest run
      features_seen_.clear();
      local_maps_seen_.clear();
      estimates_seen_.clear();
      msg::RunInfo info;
      info.header().run_id(run_id_);
      info.scenario_name("injected");
      info.viewpoint_count(viewpoints_);
      info.mode("lockstep");
      return run_info_.Write(info);
    }
    if (command == "odometry" || command == "scan" || command == "features") {
      std::uint64_t seq = 0;
      in >> seq;
      msg::Header header;
      header.run_id(run_id_);
      header.seq(seq);
      header.stamp_ns(static_cast<std::int64_t>(seq) * 500000000);
      std::vector<double> numbers;
      std::vector<msg::RangeBearing> returns;
      std::string token;
      while (in >> token) {
        if (token.rfind("run=", 0) == 0) {
          header.run_id(std::stoull(token.substr(4)));
        } else if (const auto colon = token.find(':'); colon != std::string::npos) {
          msg::RangeBearing r;
          r.range_m(std::stod(token.substr(0, colon)));
          r.bearing_rad(std::stod(token.substr(colon + 1)));
          returns.push_back(r);
        } else {
          numbers.push_back(std::stod(token));
        }
      }
      if (command == "odometry") {
        if (numbers.size() != 3) return Fail(number, "odometry wants DX DY DTHETA");
        msg::Odometry o;
        o.header(header);
        o.dx_m(numbers[0]);
        o.dy_m(numbers[1]);
        o.dtheta_rad(numbers[2]);
        return odometry_.Write(o);
      }
      if (command == "features") {
        msg::Features f;
        f.header(header);
        f.max_range_m(10.0);
        f.returns(returns);
        for (std::uint32_t i = 0; i < returns.size(); ++i) f.scan_indices().push_back(i);
        return features_out_.Write(f);
      }
      msg::Scan s;
      s.header(header);
      s.max_range_m(10.0);
      s.returns(returns);
      return scan_.Write(s);
    }
    if (command == "global-map" || command == "local-map") {
      msg::Header header;
      header.run_id(run_id_);
      std::vector<double> numbers;
      std::vector<std::vector<double>> tuples;
      std::string token;
      while (in >> token) {
        if (token.rfind("run=", 0) == 0) {
          header.run_id(std::stoull(token.substr(4)));
          continue;
        }
        std::vector<double> parts;
        std::stringstream ts(token);
        std::string part;
        while (std::getline(ts, part, ':')) parts.push_back(std::stod(part));
        if (parts.size() == 1) {
          numbers.push_back(parts[0]);
        } else {
          tuples.push_back(parts);
        }
      }
      if (command == "global-map") {
        if (numbers.size() != 4) return Fail(number, "global-map wants MINX MINY MAXX MAXY");
        msg::GlobalMap m;
        m.header(header);
        m.mapped_area().min_x_m(numbers[0]);
        m.mapped_area().min_y_m(numbers[1]);
        m.mapped_area().max_x_m(numbers[2]);
        m.mapped_area().max_y_m(numbers[3]);
        for (const auto& t : tuples) {
          if (t.size() != 2) return Fail(number, "global-map landmarks are X:Y");
          msg::Point2 p;
          p.x_m(t[0]);
          p.y_m(t[1]);
          m.landmarks().push_back(p);
        }
        return global_map_out_.Write(m);
      }
      if (numbers.size() != 1) return Fail(number, "local-map wants SEQ then ID:X:Y features");
      header.seq(static_cast<std::uint64_t>(numbers[0]));
      header.stamp_ns(static_cast<std::int64_t>(numbers[0]) * 500000000);
      msg::LocalMap m;
      m.header(header);
      for (const auto& t : tuples) {
        if (t.size() != 3) return Fail(number, "local-map features are ID:X:Y");
        msg::LocalFeature f;
        f.id(static_cast<std::uint32_t>(t[0]));
        f.x_m(t[1]);
        f.y_m(t[2]);
        f.first_seq(header.seq());
        m.features().push_back(f);
        m.observed_ids().push_back(f.id());
      }
      return local_map_out_.Write(m);
    }
    if (command == "wait-estimate") {
      std::string name;
      std::uint64_t seq = 0;
      in >> name >> seq;
      return WaitFor(
                 [&] { return estimates_seen_.count(name) && estimates_seen_[name].count(seq); }) ||
             Fail(number, "no estimate " + std::to_string(seq) + " from " + name);
    }
    if (command == "wait-local-map") {
      std::uint64_t seq = 0;
      in >> seq;
      return WaitFor([&] { return local_maps_seen_.count(seq) > 0; }) ||
             Fail(number, "no local map for seq " + std::to_string(seq));
    }
    if (command == "wait-ack") {
      std::string name;
      std::uint64_t seq = 0;
      in >> name >> seq;
      return WaitFor([&] { return acked_.count(name) && acked_[name] >= seq; }) ||
             Fail(number, "no ack " + std::to_string(seq) + " from " + name);
    }
    if (command == "wait-features") {
      std::uint64_t seq = 0;
      in >> seq;
      return WaitFor([&] { return features_seen_.count(seq) > 0; }) ||
             Fail(number, "no features for seq " + std::to_string(seq));
    }
    return Fail(number, "unknown command " + command);
  }

  void WriteSummary(std::ostream& out) const {
    out << "{\"features\": {";
    bool first = true;
    for (const auto& [seq, count] : features_seen_) {
      out << (first ? "" : ", ") << "\"" << seq << "\": " << count;
      first = false;
    }
    out << "}, \"local_maps\": {";
    first = true;
    for (const auto& [seq, count] : local_maps_seen_) {
      out << (first ? "" : ", ") << "\"" << seq << "\": " << count;
      first = false;
    }
    out << "}, \"estimates\": {";
    first = true;
    for (const auto& [name, states] : estimates_seen_) {
      out << (first ? "" : ", ") << "\"" << name << "\": {";
      bool first_state = true;
      for (const auto& [seq, state] : states) {
        out << (first_state ? "" : ", ") << "\"" << seq << "\": " << state;
        first_state = false;
      }
      out << "}";
      first = false;
    }
    out << "}, \"acks\": {";
    first = true;
    for (const auto& [name, seq] : acked_) {
      out << (first ? "" : ", ") << "\"" << name << "\": " << seq;
      first = false;
    }
    out << "}}\n";
  }

 private:
  template <class Predicate>
  bool WaitFor(Predicate done) {
    const auto deadline = Clock::now() + timeout_;
    while (Clock::now() < deadline && !ShutdownRequested()) {
      Poll();
      if (done()) return true;
      wakeup_.WaitFor(std::chrono::milliseconds(100));
    }
    Poll();
    return done();
  }

  void Poll() {
    std::vector<msg::Ack> acks;
    acks_.Take(&acks);
    for (const auto& a : acks) {
      if (a.header().run_id() != run_id_) continue;
      auto& last = acked_[a.consumer()];
      last = std::max(last, a.header().seq());
    }
    std::vector<msg::LocalMap> maps;
    local_map_.Take(&maps);
    for (const auto& m : maps) {
      if (m.header().run_id() == run_id_) local_maps_seen_[m.header().seq()] = m.features().size();
    }
    std::vector<msg::Estimate> estimates;
    estimates_.Take(&estimates);
    for (const auto& e : estimates) {
      // The state as its enum value: 0 waiting-for-map, 1 no-hypothesis, 2 candidate, 3 relocated.
      if (e.header().run_id() == run_id_) {
        estimates_seen_[e.scheme()][e.header().seq()] = static_cast<int>(e.state());
      }
    }
    std::vector<msg::Features> features;
    features_.Take(&features);
    for (const auto& f : features) {
      if (f.header().run_id() == run_id_) features_seen_[f.header().seq()] = f.returns().size();
    }
  }

  static bool Fail(int number, const std::string& what) {
    std::cerr << "reloc-inject: script line " << number << ": " << what << "\n";
    return false;
  }

  dds::Wakeup wakeup_;
  dds::Participant participant_;
  dds::Writer<msg::RunInfoPubSubType> run_info_;
  dds::Writer<msg::OdometryPubSubType> odometry_;
  dds::Writer<msg::ScanPubSubType> scan_;
  dds::Reader<msg::FeaturesPubSubType> features_;
  dds::Writer<msg::FeaturesPubSubType> features_out_;
  dds::Reader<msg::LocalMapPubSubType> local_map_;
  dds::Reader<msg::AckPubSubType> acks_;
  dds::Writer<msg::GlobalMapPubSubType> global_map_out_;
  dds::Writer<msg::LocalMapPubSubType> local_map_out_;
  dds::Reader<msg::EstimatePubSubType> estimates_;
  std::map<std::string, std::map<std::uint64_t, int>> estimates_seen_;
  Clock::duration timeout_;
  std::uint64_t run_id_ = 0;
  std::uint32_t viewpoints_ = 0;
  std::map<std::string, std::uint64_t> acked_;
  std::map<std::uint64_t, std::size_t> features_seen_;
  std::map<std::uint64_t, std::size_t> local_maps_seen_;
};

}  // namespace

int main(int argc, char** argv) {
  reloc::InstallShutdownHandler();
  CLI::App app{"reloc-inject: scripted fake sensor source for bad-input tests"};
  reloc::CommonOptions common;
  std::string script_path, summary_path;
  double timeout_s = 30.0;
  app.add_option("--script", script_path, "Script file")->required();
  app.add_option("--summary", summary_path, "JSON summary file");
  app.add_option("--timeout-s", timeout_s, "Longest wait of one wait command");
  reloc::AddCommonOptions(app, common);
  if (const int status = reloc::ParseCommandLine(app, argc, argv); status >= 0) return status;
  reloc::SetupCommon("reloc-inject", common);
  std::ifstream script(script_path);
  if (!script) {
    std::cerr << "reloc-inject: cannot open " << script_path << "\n";
    return 2;
  }
  Injector injector(common, timeout_s);
  std::string line;
  int number = 0;
  int status = 0;
  while (std::getline(script, line)) {
    if (!injector.Execute(line, ++number)) {
      status = 1;
      break;
    }
  }
  if (!summary_path.empty()) {
    std::ofstream out(summary_path);
    injector.WriteSummary(out);
  }
  return status;
}
