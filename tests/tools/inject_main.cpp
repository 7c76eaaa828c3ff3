// reloc-inject: a scripted fake sensor source for the multi-process bad-input tests. It publishes
// run_info, odometry and scan samples exactly as a script says (malformed ones included), waits
// for a consumer's acknowledgements or features where the script says so, and writes a JSON
// summary of the features and acks it received. A write that cannot complete within --timeout-s
// (a reader that stopped acknowledging) fails its line with a message; it never hangs.
//
// Script, one command per line ('#' comments):
//   run RUN_ID VIEWPOINTS [robots=N]           publish run_info (latched) of robot 1 (robots 1 to
//                                              N), VIEWPOINTS each; later lines use RUN_ID
//   finish [R:COUNT ...]                       that run_info again, finished; robot R with COUNT
//                                              viewpoints (fewer: the source ended it early)
//   odometry SEQ DX DY DTHETA [run=ID]         stamp = SEQ * 0.5 s
//   scan SEQ [run=ID] [R:B ...]                R and B may be nan, inf, -inf or negative
//   features SEQ [run=ID] [R:B ...]            as the detector would publish them (for seif)
//   wait-ack NAME SEQ [robot=N]                until NAME acknowledged SEQ (or later)
//   wait-features SEQ                          until features of SEQ arrived
//   wait-local-map SEQ                         until a local map of SEQ arrived
//   global-map [run=ID] MINX MINY MAXX MAXY [X:Y ...]   the mapped area and its landmarks (latched)
//              [part=K parts=N first=F count=C]       as part K of N, landmarks F.. of C (default:
//                                              the whole map in one part)
//   local-map SEQ [run=ID] [ID:X:Y ...]        as seif would publish it; all listed ids observed
//   wait-estimate NAME SEQ                     until relocator NAME's estimate of SEQ arrived
//   truth SEQ X Y THETA [run=ID] [fill=N]       ground truth: the robot's pose, N returns
//   estimate NAME SEQ X Y THETA [run=ID] [groups=N]  a valid estimate of relocator NAME
//   ack NAME SEQ [run=ID]                      an acknowledgement in consumer NAME's name
//   sleep SECONDS
//   flood N RETURNS [run=ID] [seconds=S]       once a scan reader matched: N scans (seq 1..N)
//                                              of RETURNS returns each, as fast as the readers
//                                              take them, for at most S s
//                                              (default 30); prints "flooded K" (K written)
//   wait-matched TOPIC N                       until this injector's writer on TOPIC has N
//                                              readers (its own reader of features, local_map,
//                                              estimate or ack counts), then prints
//                                              "matched TOPIC"
//   adopt-run                                  until another source's run_info arrives; later
//                                              lines use its run id (bad input within a real run)
// Every viewpoint sample (odometry, scan, features, local-map, truth, estimate, ack) is robot 1's
// unless robot=N says otherwise.
// scan, features, local-map, global-map and truth take fill=N: N more returns (1 m, 0 rad),
// features (ids from 100000, at 1,1), landmarks (at 1,1) or true returns, for oversized samples.
#include <chrono>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "AckPubSubTypes.h"
#include "EstimatePubSubTypes.h"
#include "FeaturesPubSubTypes.h"
#include "GlobalMapPubSubTypes.h"
#include "GroundTruthPubSubTypes.h"
#include "LocalMapPubSubTypes.h"
#include "OdometryPubSubTypes.h"
#include "RunInfoPubSubTypes.h"
#include "ScanPubSubTypes.h"
#include "reloc/app/logging.h"
#include "reloc/common/config_error.h"
#include "reloc/common/local_map_delta.h"
#include "reloc/node/cli.h"
#include "reloc/node/convert.h"
#include "reloc/node/endpoints.h"
#include "reloc/node/shutdown.h"
#include "reloc/node/topics.h"

namespace {

namespace dds = reloc::dds;
namespace msg = reloc::msg;
namespace topics = reloc::topics;
using reloc::CommonOptions;
using reloc::ShutdownRequested;
using Clock = std::chrono::steady_clock;

// The robot of the injected run (robot=N in a line: another one, e.g. one the run does not have).
constexpr std::uint32_t kRobot = 1;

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
        truth_out_(participant_, topics::kGroundTruth, dds::QosPreset::kStream),
        estimates_out_(participant_, topics::kEstimate, dds::QosPreset::kStream),
        acks_out_(participant_, topics::kAck, dds::QosPreset::kStream),
        run_info_in_(participant_, topics::kRunInfo, dds::QosPreset::kLatched, &wakeup_),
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
      std::uint32_t robots = 1;
      std::string token;
      while (in >> token) {
        if (token.rfind("robots=", 0) != 0) return Fail(number, "unknown key in " + token);
        robots = static_cast<std::uint32_t>(std::stoul(token.substr(7)));
      }
      acked_.clear();  // waits and the summary are about the newest run
      features_seen_.clear();
      local_maps_seen_.clear();
      local_maps_.Reset();
      estimates_seen_.clear();
      msg::RunInfo info;
      info.header().run_id(run_id_);
      info.scenario_name("injected");
      info.viewpoint_count(viewpoints_ * robots);
      for (std::uint32_t r = kRobot; r < kRobot + robots; ++r) {
        msg::RobotRun robot;
        robot.robot(r);
        robot.viewpoint_count(viewpoints_);
        info.robots().push_back(robot);
      }
      info.mode("lockstep");
      run_info_sent_ = info;
      return Send(run_info_, info, number);
    }
    if (command == "finish") {
      msg::RunInfo info = run_info_sent_;
      info.finished(true);
      std::string token;
      while (in >> token) {
        const auto colon = token.find(':');
        if (colon == std::string::npos) return Fail(number, "finish wants R:COUNT");
        const auto robot = static_cast<std::uint32_t>(std::stoul(token.substr(0, colon)));
        const auto count = static_cast<std::uint32_t>(std::stoul(token.substr(colon + 1)));
        for (auto& r : info.robots()) {
          if (r.robot() == robot) r.viewpoint_count(count);
        }
      }
      // The script's last line, typically: every reader has it before the injector exits.
      return Send(run_info_, info, number) &&
             (run_info_.WaitForAcknowledgments(std::chrono::milliseconds(5000)) ||
              Fail(number, "finished run_info not acknowledged by every reader within 5 s"));
    }
    if (command == "odometry" || command == "scan" || command == "features") {
      std::uint64_t seq = 0;
      in >> seq;
      msg::Header header;
      header.run_id(run_id_);
      header.robot(kRobot);
      header.seq(seq);
      header.stamp_ns(static_cast<std::int64_t>(seq % (1u << 30)) * 500000000);
      std::vector<double> numbers;
      std::vector<msg::RangeBearing> returns;
      std::string token;
      std::size_t fill = 0;
      while (in >> token) {
        if (token.rfind("run=", 0) == 0) {
          header.run_id(std::stoull(token.substr(4)));
        } else if (token.rfind("robot=", 0) == 0) {
          header.robot(static_cast<std::uint32_t>(std::stoul(token.substr(6))));
        } else if (token.rfind("fill=", 0) == 0) {
          fill = std::stoull(token.substr(5));
        } else if (const auto colon = token.find(':'); colon != std::string::npos) {
          msg::RangeBearing r;
          r.range_m(std::stod(token.substr(0, colon)));
          r.bearing_rad(std::stod(token.substr(colon + 1)));
          returns.push_back(r);
        } else {
          numbers.push_back(std::stod(token));
        }
      }
      msg::RangeBearing filler;
      filler.range_m(1.0);
      returns.insert(returns.end(), fill, filler);
      if (command == "odometry") {
        if (numbers.size() != 3) return Fail(number, "odometry wants DX DY DTHETA");
        msg::Odometry o;
        o.header(header);
        o.dx_m(numbers[0]);
        o.dy_m(numbers[1]);
        o.dtheta_rad(numbers[2]);
        return Send(odometry_, o, number);
      }
      if (command == "features") {
        msg::Features f;
        f.header(header);
        f.max_range_m(10.0);
        f.returns(returns);
        for (std::uint32_t i = 0; i < returns.size(); ++i) f.scan_indices().push_back(i);
        return Send(features_out_, f, number);
      }
      msg::Scan s;
      s.header(header);
      s.max_range_m(10.0);
      s.returns(returns);
      return Send(scan_, s, number);
    }
    if (command == "global-map" || command == "local-map") {
      msg::Header header;
      header.run_id(run_id_);
      if (command == "local-map") {
        std::uint64_t seq = 0;
        if (!(in >> seq)) return Fail(number, "local-map wants SEQ then ID:X:Y features");
        header.robot(kRobot);
        header.seq(seq);
        header.stamp_ns(static_cast<std::int64_t>(seq % (1u << 30)) * 500000000);
      }
      std::vector<double> numbers;
      std::vector<std::vector<double>> tuples;
      std::string token;
      std::size_t fill = 0;
      std::map<std::string, std::uint32_t> part_keys;  // global-map: part= parts= first= count=
      while (in >> token) {
        if (token.rfind("run=", 0) == 0) {
          header.run_id(std::stoull(token.substr(4)));
          continue;
        }
        if (token.rfind("robot=", 0) == 0) {
          header.robot(static_cast<std::uint32_t>(std::stoul(token.substr(6))));
          continue;
        }

        if (token.rfind("fill=", 0) == 0) {
          fill = std::stoull(token.substr(5));
          continue;
        }
        if (const auto eq = token.find('='); eq != std::string::npos) {
          if (command != "global-map") return Fail(number, "unknown key in " + token);
          part_keys[token.substr(0, eq)] =
              static_cast<std::uint32_t>(std::stoul(token.substr(eq + 1)));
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
        msg::GlobalMapPart m;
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
        msg::Point2 filler;
        filler.x_m(1.0);
        filler.y_m(1.0);
        m.landmarks().insert(m.landmarks().end(), fill, filler);
        // One whole map in one part unless the keys say otherwise.
        const auto key = [&](const char* name, std::uint32_t otherwise) {
          const auto it = part_keys.find(name);
          return it == part_keys.end() ? otherwise : it->second;
        };
        m.part(key("part", 0));
        m.part_count(key("parts", 1));
        m.first_landmark(key("first", 0));
        m.landmark_count(key("count", static_cast<std::uint32_t>(m.landmarks().size())));
        return Send(global_map_out_, m, number);
      }
      if (!numbers.empty()) return Fail(number, "local-map wants SEQ then ID:X:Y features");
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
      for (std::size_t i = 0; i < fill; ++i) {
        msg::LocalFeature f;
        f.id(static_cast<std::uint32_t>(100000 + i));
        f.x_m(1.0);
        f.y_m(1.0);
        f.first_seq(header.seq());
        m.features().push_back(f);
      }
      return Send(local_map_out_, m, number);
    }
    if (command == "truth" || command == "estimate" || command == "ack") {
      return WriteOther(command, in, number);
    }
    if (command == "wait-matched") {
      std::string topic;
      int readers = 0;
      in >> topic >> readers;
      const std::map<std::string, std::function<int()>> writers = {
          {"odometry", [&] { return odometry_.matched(); }},
          {"scan", [&] { return scan_.matched(); }},
          {"features", [&] { return features_out_.matched(); }},
          {"local_map", [&] { return local_map_out_.matched(); }},
          {"ground_truth", [&] { return truth_out_.matched(); }},
          {"estimate", [&] { return estimates_out_.matched(); }},
          {"ack", [&] { return acks_out_.matched(); }}};
      const auto writer = writers.find(topic);
      if (writer == writers.end()) return Fail(number, "wait-matched: no writer on " + topic);
      const bool matched = WaitFor([&] { return writer->second() >= readers; });
      if (matched) std::cout << "matched " << topic << std::endl;
      return matched ||
             Fail(number, topic + " has fewer than " + std::to_string(readers) + " readers");
    }
    if (command == "adopt-run") {
      const auto own = run_id_;
      const bool found = WaitFor([&] {
        std::vector<msg::RunInfo> infos;
        run_info_in_.Take(&infos);
        for (const auto& info : infos) {
          if (info.header().run_id() != own && info.scenario_name() != "injected") {
            run_id_ = info.header().run_id();
            viewpoints_ = info.viewpoint_count();
          }
        }
        return run_id_ != own;
      });
      return found || Fail(number, "no other source's run_info");
    }
    if (command == "flood") {
      std::size_t count = 0, size = 0;
      double seconds = 30.0;
      if (!(in >> count >> size)) return Fail(number, "flood wants N RETURNS");
      msg::Scan s;
      s.header().run_id(run_id_);
      s.header().robot(kRobot);
      s.max_range_m(10.0);
      msg::RangeBearing r;
      r.range_m(1.0);
      s.returns().assign(size, r);
      std::string token;
      while (in >> token) {
        if (token.rfind("run=", 0) == 0) s.header().run_id(std::stoull(token.substr(4)));
        if (token.rfind("seconds=", 0) == 0) seconds = std::stod(token.substr(8));
      }
      // Written before a reader matched, a flood would only pass through the writer's history.
      if (!WaitFor([&] { return scan_.matched() > 0; })) return Fail(number, "no scan reader");
      const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                               std::chrono::duration<double>(seconds));
      const auto keep_trying = [&] { return Clock::now() < deadline && !ShutdownRequested(); };
      std::size_t written = 0;
      for (std::uint64_t seq = 1; seq <= count && keep_trying(); ++seq) {
        s.header().seq(seq);
        if (!scan_.Write(s, keep_trying)) break;
        ++written;
      }
      std::cout << "flooded " << written << std::endl;
      return true;
    }
    if (command == "sleep") {
      double seconds = 0.0;
      in >> seconds;
      std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
      return true;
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
      std::string name, token;
      std::uint64_t seq = 0;
      in >> name >> seq;
      std::uint32_t robot = kRobot;
      if (in >> token) {
        if (token.rfind("robot=", 0) != 0) return Fail(number, "unknown key in " + token);
        robot = static_cast<std::uint32_t>(std::stoul(token.substr(6)));
      }
      const auto key = std::make_pair(name, robot);
      return WaitFor([&] { return acked_.count(key) && acked_[key] >= seq; }) ||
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
    for (const auto& [key, seq] : acked_) {
      // Robot 1's under the consumer's name, another robot's as "NAME robot N".
      out << (first ? "" : ", ") << "\"" << key.first
          << (key.second == kRobot ? std::string() : " robot " + std::to_string(key.second))
          << "\": " << seq;
      first = false;
    }
    out << "}}\n";
  }

 private:
  // truth, estimate and ack lines (see the script's description above).
  bool WriteOther(const std::string& command, std::istringstream& in, int number) {
    std::string name;
    if (command != "truth") in >> name;
    std::uint64_t seq = 0;
    if (!(in >> seq)) return Fail(number, command + " wants a SEQ");
    msg::Header header;
    header.run_id(run_id_);
    header.robot(kRobot);
    header.seq(seq);
    header.stamp_ns(static_cast<std::int64_t>(seq % (1u << 30)) * 500000000);
    std::vector<double> numbers;
    std::size_t fill = 0, groups = 0;
    std::string token;
    while (in >> token) {
      if (token.rfind("run=", 0) == 0) {
        header.run_id(std::stoull(token.substr(4)));
      } else if (token.rfind("robot=", 0) == 0) {
        header.robot(static_cast<std::uint32_t>(std::stoul(token.substr(6))));
      } else if (token.rfind("fill=", 0) == 0) {
        fill = std::stoull(token.substr(5));
      } else if (token.rfind("groups=", 0) == 0) {
        groups = std::stoull(token.substr(7));
      } else {
        numbers.push_back(std::stod(token));
      }
    }
    if (command == "ack") {
      msg::Ack a;
      a.consumer(name);
      a.header(header);
      return Send(acks_out_, a, number);
    }
    if (numbers.size() != 3) return Fail(number, command + " wants X Y THETA");
    msg::Pose2 pose;
    pose.x_m(numbers[0]);
    pose.y_m(numbers[1]);
    pose.theta_rad(numbers[2]);
    if (command == "truth") {
      msg::GroundTruth t;
      t.header(header);
      t.robot_in_world(pose);
      msg::TrueReturn r;
      r.landmark_id(0);
      r.map_index(0);
      r.object_id(-1);
      t.returns().insert(t.returns().end(), fill, r);
      return Send(truth_out_, t, number);
    }
    msg::Estimate e;
    e.scheme(name);
    e.header(header);
    e.state(msg::RelocationState::RELOCATED);
    e.valid(true);
    e.global_from_local(pose);
    e.raw_global_from_local(pose);
    e.robot_in_global(pose);
    e.group_sizes().assign(groups, 1);
    e.group_draws().assign(groups, 1);
    return Send(estimates_out_, e, number);
  }

  // Writes one sample of script line `number`, waiting at most --timeout-s while the writer's
  // history is full: a reader that stops acknowledging fails the line instead of hanging it.
  template <class Writer, class Sample>
  bool Send(Writer& writer, const Sample& sample, int number) {
    const auto deadline = Clock::now() + timeout_;
    return writer.Write(sample, [&] { return Clock::now() < deadline && !ShutdownRequested(); }) ||
           Fail(number, "write failed, or its history stayed full for --timeout-s");
  }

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
      // The ready ack (robot 0, seq 0) as robot 1's seq 0: `wait-ack NAME 0` waits for it.
      auto& last = acked_[{a.consumer(), std::max(a.header().robot(), kRobot)}];
      last = std::max(last, a.header().seq());
    }
    std::vector<msg::LocalMap> maps;
    local_map_.Take(&maps);
    for (const auto& m : maps) {
      if (m.header().run_id() != run_id_) continue;
      // The whole map's features (SEIF may send what changed): -1 for a delta on a map not held.
      reloc::LocalMap whole;
      const auto result = local_maps_.Apply(reloc::FromIdl(m), reloc::DeltaOf(m), &whole);
      local_maps_seen_[m.header().seq()] = reloc::LocalMapDecoder::Whole(result)
                                               ? static_cast<long long>(whole.features.size())
                                               : -1;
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
  dds::Writer<msg::GlobalMapPartPubSubType> global_map_out_;
  dds::Writer<msg::LocalMapPubSubType> local_map_out_;
  dds::Reader<msg::EstimatePubSubType> estimates_;
  dds::Writer<msg::GroundTruthPubSubType> truth_out_;
  dds::Writer<msg::EstimatePubSubType> estimates_out_;
  dds::Writer<msg::AckPubSubType> acks_out_;
  dds::Reader<msg::RunInfoPubSubType> run_info_in_;
  std::map<std::string, std::map<std::uint64_t, int>> estimates_seen_;
  Clock::duration timeout_;
  std::uint64_t run_id_ = 0;
  std::uint32_t viewpoints_ = 0;
  msg::RunInfo run_info_sent_;  // by the newest `run` line
  // The newest seq acknowledged, by consumer and robot.
  std::map<std::pair<std::string, std::uint32_t>, std::uint64_t> acked_;
  std::map<std::uint64_t, std::size_t> features_seen_;
  std::map<std::uint64_t, long long> local_maps_seen_;
  reloc::LocalMapDecoder local_maps_;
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
  app.add_option("--timeout-s",
                 timeout_s,
                 "Longest wait of one wait command, and of one write while the writer's history is "
                 "full (then the line fails)");
  reloc::AddCommonOptions(app, common);
  return reloc::RunMain("reloc-inject", app, argc, argv, [&] {
    reloc::SetupCommon("reloc-inject", common);
    std::ifstream script(script_path);
    if (!script) throw reloc::ConfigError("cannot open " + script_path);
    Injector injector(common, timeout_s);
    std::string line;
    int number = 0;
    int status = 0;
    while (std::getline(script, line)) {
      if (!injector.Execute(line, ++number)) {
        status = reloc::kRuntimeFailureExit;
        break;
      }
    }
    if (!summary_path.empty()) {
      std::ofstream out(summary_path);
      injector.WriteSummary(out);
    }
    return status;
  });
}
