// dds-echo-bare: dds-ping's round trip over Fast DDS alone, without the project's layer (no
// reloc::dds Participant, endpoints or QoS presets): a participant from the factory's default
// QoS after loading the same XML profile (so the traffic stays where the profile keeps it), one
// keep-last-1 writer and reader per direction (reliable; --best-effort), the writer asynchronous
// (--synchronous: in the calling thread), and the thread that takes woken by a WaitSet on the
// reader's data-available status (--listener: each sample handled in the reader's listener, on
// the receive thread, with no wake-up of another thread). `--role pong` echoes what `--role
// ping` sends; ping prints one-way latency (round trip / 2) per size as dds-ping does, so the
// two, and ddsperf, stand side by side (scripts/bench-pipeline).
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "ScanPubSubTypes.h"
#include "reloc/app/cli.h"
#include "reloc/common/config_error.h"
#include "reloc/node/dds_settings.h"
#include "round_trips.h"

namespace reloc {
namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using eprosima::fastrtps::types::ReturnCode_t;

struct BareOptions {
  std::string role;
  int domain = 0;
  std::string profile;  // empty: the project's default
  bool synchronous = false;
  bool best_effort = false;  // instead of reliable: what reliability costs
  bool listener = false;     // handle each sample in the reader's listener (the receive thread)
  std::vector<std::size_t> sizes = {64, 512, 4096, 16384};
  int count = 2000;
  int warmup = 100;
  double timeout_s = 30.0;
  std::string json;
};

class CallbackListener : public fdds::DataReaderListener {
 public:
  explicit CallbackListener(std::function<void()> on_data) : on_data_(std::move(on_data)) {}
  void on_data_available(fdds::DataReader*) override { on_data_(); }

 private:
  std::function<void()> on_data_;
};

// The participant and one writer and reader, deleted in order. With `on_data`, the reader's
// listener calls it on the receive thread; without, Take waits on a WaitSet.
class Endpoints {
 public:
  Endpoints(const BareOptions& o,
            const char* out_topic,
            const char* in_topic,
            std::function<void()> on_data = nullptr) {
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    const std::string profile = dds::ResolveDdsSettings(o.profile, "", "").profile_path;
    if (factory->load_XML_profiles_file(profile) != ReturnCode_t::RETCODE_OK) {
      throw ConfigError("cannot load DDS profile file " + profile);
    }
    // The factory's default QoS: the profile's default participant (never a fresh QoS, which
    // would ignore the profile).
    participant_ = factory->create_participant(o.domain, factory->get_default_participant_qos());
    if (participant_ == nullptr) throw std::runtime_error("cannot create the participant");
    type_.register_type(participant_);
    out_topic_ =
        participant_->create_topic(out_topic, type_.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    in_topic_ =
        participant_->create_topic(in_topic, type_.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    fdds::DataWriterQos wq = publisher_->get_default_datawriter_qos();
    const auto reliability =
        o.best_effort ? fdds::BEST_EFFORT_RELIABILITY_QOS : fdds::RELIABLE_RELIABILITY_QOS;
    wq.reliability().kind = reliability;
    wq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    wq.history().depth = 1;
    wq.publish_mode().kind =
        o.synchronous ? fdds::SYNCHRONOUS_PUBLISH_MODE : fdds::ASYNCHRONOUS_PUBLISH_MODE;
    writer_ = publisher_->create_datawriter(out_topic_, wq);
    fdds::DataReaderQos rq = subscriber_->get_default_datareader_qos();
    rq.reliability().kind = reliability;
    rq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    rq.history().depth = 1;
    if (on_data) listener_ = std::make_unique<CallbackListener>(std::move(on_data));
    reader_ = subscriber_->create_datareader(
        in_topic_,
        rq,
        listener_.get(),
        listener_ ? fdds::StatusMask::data_available() : fdds::StatusMask::none());
    if (writer_ == nullptr || reader_ == nullptr) {
      throw std::runtime_error("cannot create the writer or the reader");
    }
    condition_ = &reader_->get_statuscondition();
    condition_->set_enabled_statuses(fdds::StatusMask::data_available());
    waitset_.attach_condition(*condition_);
  }
  ~Endpoints() {
    waitset_.detach_condition(*condition_);
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  Endpoints(const Endpoints&) = delete;
  Endpoints& operator=(const Endpoints&) = delete;

  bool Matched() const {
    fdds::PublicationMatchedStatus pub;
    fdds::SubscriptionMatchedStatus sub;
    writer_->get_publication_matched_status(pub);
    reader_->get_subscription_matched_status(sub);
    return pub.current_count > 0 && sub.current_count > 0;
  }
  bool Write(msg::Scan& sample) { return writer_->write(&sample); }
  // Takes one sample if one is there (listener mode).
  bool TakeNow(msg::Scan* sample) {
    fdds::SampleInfo info;
    while (reader_->take_next_sample(sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) return true;
    }
    return false;
  }
  // Waits (at most `timeout`) for data, then takes one sample; false when none came.
  bool Take(msg::Scan* sample, std::chrono::milliseconds timeout) {
    fdds::SampleInfo info;
    while (true) {
      if (reader_->take_next_sample(sample, &info) == ReturnCode_t::RETCODE_OK) {
        if (info.valid_data) return true;
        continue;
      }
      fdds::ConditionSeq active;
      const auto ms = timeout.count();
      if (waitset_.wait(active,
                        eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ms / 1000),
                                                       static_cast<std::uint32_t>(ms % 1000) *
                                                           1000000)) != ReturnCode_t::RETCODE_OK) {
        return false;
      }
    }
  }

 private:
  fdds::TypeSupport type_{new msg::ScanPubSubType()};
  std::unique_ptr<CallbackListener> listener_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Topic* out_topic_ = nullptr;
  fdds::Topic* in_topic_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
  fdds::StatusCondition* condition_ = nullptr;
  fdds::WaitSet waitset_;
};

bool WaitMatched(const Endpoints& e, double timeout_s) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (!e.Matched()) {
    if (Clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

int Pong(const BareOptions& o) {
  std::atomic<std::int64_t> last_echo_ns{0};
  Endpoints* endpoints = nullptr;
  msg::Scan echoed;
  std::function<void()> echo_in_listener;
  if (o.listener) {
    echo_in_listener = [&] {
      while (endpoints != nullptr && endpoints->TakeNow(&echoed)) {
        endpoints->Write(echoed);
        last_echo_ns = Clock::now().time_since_epoch().count();
      }
    };
  }
  Endpoints e(o, "reloc/bench/bare-pong", "reloc/bench/bare-ping", echo_in_listener);
  endpoints = &e;
  if (!WaitMatched(e, o.timeout_s)) {
    std::cerr << "dds-echo-bare: no pinger within " << o.timeout_s << " s\n";
    return 1;
  }
  // Echoes until the pinger has been silent for 2 s (it is done or gone).
  if (o.listener) {
    last_echo_ns = Clock::now().time_since_epoch().count();
    while (Clock::now().time_since_epoch().count() - last_echo_ns < 2'000'000'000) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    endpoints = nullptr;
    return 0;
  }
  msg::Scan sample;
  while (e.Take(&sample, std::chrono::milliseconds(2000))) e.Write(sample);
  return 0;
}

// Listener mode: each pong is taken on the receive thread, which sends the next ping at once.
struct ListenerRound {
  std::mutex mutex;
  std::condition_variable done;
  int remaining = 0;
  int warmup = 0;
  std::uint64_t seq = 0;
  Clock::time_point t0;
  msg::Scan sample, back;
  std::vector<double>* one_way_us = nullptr;
  Endpoints* endpoints = nullptr;
};
// The listener's side: `in_flight` is the round being measured (null between rounds).
void OnPong(const std::atomic<ListenerRound*>& in_flight) {
  ListenerRound* r = in_flight.load();
  if (r == nullptr) return;
  std::lock_guard<std::mutex> lock(r->mutex);
  while (r->remaining > 0 && r->endpoints->TakeNow(&r->back)) {
    if (r->back.header().seq() != r->seq) continue;
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - r->t0).count();
    if (r->warmup > 0) {
      --r->warmup;
    } else {
      r->one_way_us->push_back(us / 2);
      --r->remaining;
    }
    if (r->remaining == 0) {
      r->done.notify_all();
      return;
    }
    r->sample.header().seq(++r->seq);
    r->t0 = Clock::now();
    r->endpoints->Write(r->sample);
  }
}

bool PingInListener(const BareOptions& o,
                    Endpoints& endpoints,
                    std::atomic<ListenerRound*>& in_flight,
                    const msg::Scan& sample,
                    std::uint64_t* seq,
                    std::vector<double>* one_way_us) {
  ListenerRound r;
  r.remaining = o.count;
  r.warmup = o.warmup;
  r.sample = sample;
  r.one_way_us = one_way_us;
  r.endpoints = &endpoints;
  std::unique_lock<std::mutex> lock(r.mutex);
  in_flight = &r;
  r.seq = ++*seq;
  r.sample.header().seq(r.seq);
  r.t0 = Clock::now();
  r.endpoints->Write(r.sample);
  // A sample written before the peer's reader has matched this writer is lost (volatile
  // durability): one with no answer within a second is written again, for at most 10 s.
  bool finished = false;
  for (int tries = 0; tries < 10 && !finished; ++tries) {
    const std::uint64_t before = r.seq;
    finished = r.done.wait_for(lock, std::chrono::seconds(1), [&] { return r.remaining == 0; });
    if (!finished && r.seq == before) {
      r.t0 = Clock::now();
      r.endpoints->Write(r.sample);
    } else {
      tries = -1;  // progress: the 10 s are for silence
    }
  }
  in_flight = nullptr;
  *seq = r.seq;
  if (!finished) std::cerr << "dds-echo-bare: a pong never came back\n";
  return finished;
}

int Ping(const BareOptions& o) {
  std::atomic<ListenerRound*> in_flight{nullptr};
  Endpoints e(o,
              "reloc/bench/bare-ping",
              "reloc/bench/bare-pong",
              o.listener ? std::function<void()>([&in_flight] { OnPong(in_flight); }) : nullptr);
  if (!WaitMatched(e, o.timeout_s)) {
    std::cerr << "dds-echo-bare: no ponger within " << o.timeout_s << " s\n";
    return 1;
  }
  std::ostringstream json;
  json << "{\"synchronous\": " << (o.synchronous ? "true" : "false")
       << ", \"listener\": " << (o.listener ? "true" : "false")
       << ", \"best_effort\": " << (o.best_effort ? "true" : "false") << ", \"sizes\": [";
  std::cout << kRoundTripTableHeader;
  std::uint64_t seq = 0;
  for (std::size_t k = 0; k < o.sizes.size(); ++k) {
    msg::Scan sample, back;
    sample.returns().resize(ReturnsFor(o.sizes[k]));
    std::vector<double> one_way_us;
    if (o.listener) {
      if (!PingInListener(o, e, in_flight, sample, &seq, &one_way_us)) return 1;
    }
    for (int i = 0; !o.listener && i < o.warmup + o.count; ++i) {
      sample.header().seq(++seq);
      const auto t0 = Clock::now();
      if (!e.Write(sample)) {
        std::cerr << "dds-echo-bare: write failed\n";
        return 1;
      }
      int silent_s = 0;
      do {
        if (!e.Take(&back, std::chrono::milliseconds(1000))) {
          if (++silent_s == 10) {
            std::cerr << "dds-echo-bare: sample " << seq << " never came back\n";
            return 1;
          }
          e.Write(sample);  // lost before the peer's reader matched this writer: again
        }
      } while (back.header().seq() != seq);
      const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
      if (i >= o.warmup) one_way_us.push_back(us / 2);
    }
    ReportSize(o.sizes[k], one_way_us, k == 0, std::cout, json);
  }
  json << "]}\n";
  if (!o.json.empty()) std::ofstream(o.json) << json.str();
  return 0;
}

}  // namespace
}  // namespace reloc

int main(int argc, char** argv) {
  CLI::App app{
      "dds-echo-bare: dds-ping's round trip over Fast DDS alone, without the project's layer"};
  reloc::BareOptions o;
  app.add_option("--role", o.role, "ping (measures) or pong (echoes)")
      ->required()
      ->check(CLI::IsMember({"ping", "pong"}));
  app.add_option("--domain", o.domain, "DDS domain")->capture_default_str();
  app.add_option("--dds-profile", o.profile, "Fast DDS XML profile (default: the project's)");
  app.add_flag("--synchronous", o.synchronous, "Write in the calling thread (default: async)");
  app.add_flag("--best-effort", o.best_effort, "Best-effort endpoints (default: reliable)");
  app.add_flag("--listener",
               o.listener,
               "Handle each sample in the reader's listener, on the receive thread (default: a "
               "WaitSet wakes the main thread)");
  app.add_option("--sizes", o.sizes, "Payload sizes in bytes (comma-separated)")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--count", o.count, "Round trips measured per size")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--warmup", o.warmup, "Round trips not measured, per size")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--timeout-s", o.timeout_s, "Give up when the peer is not there by then")
      ->capture_default_str();
  app.add_option("--json", o.json, "Also write the figures here");
  return reloc::RunMain("dds-echo-bare", app, argc, argv, [&] {
    return o.role == "ping" ? reloc::Ping(o) : reloc::Pong(o);
  });
}
