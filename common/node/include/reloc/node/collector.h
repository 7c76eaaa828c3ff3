#pragma once
// The skeleton of a collector: a lockstep consumer at the end of the pipeline that follows one run
// of the streams it reads and ends with it (the evaluator, the recorder). It owns the participant,
// the run_info reader, the readers of the streams it follows and its acknowledgements; it follows
// the newest run (samples of a run not announced yet are kept and handed over once it is, stream
// by stream in the order they were followed), sends ready (ack 0) once every stream needed for it
// has a writer, refreshes the health file and runs until the collector says the run is done, a
// signal, or the timeout.
//
// Stream topics (kStream) are taken once a run is followed and wait in their readers until then;
// latched topics (the global map's parts) are taken from the start.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "RunInfoPubSubTypes.h"
#include "reloc/node/ack_sender.h"
#include "reloc/node/cli.h"
#include "reloc/node/endpoints.h"
#include "reloc/node/run_follower.h"
#include "reloc/node/shutdown.h"
#include "reloc/node/wakeup.h"

namespace reloc::dds {

class Collector {
 public:
  template <class Sample>
  using Handler = std::function<void(const Sample&)>;

  struct Hooks {
    // Every run_info of the followed run; `starts` for the one that starts it: reset the per-run
    // state then (the run's early samples are handed to the handlers right after).
    std::function<void(const msg::RunInfo& info, bool starts)> run_info;
    // After each round of samples, while a run is followed: acknowledge what is complete.
    std::function<void()> after_samples;
    // The followed run is complete.
    std::function<bool()> done;
    // Appended to the timeout's error line, e.g. " at viewpoint 12".
    std::function<std::string()> progress;
  };

  // `consumer`: the name in the lockstep acknowledgements.
  Collector(const std::string& participant_name,
            const CommonOptions& common,
            const std::string& consumer);

  // Follows a topic (before Run): `add` gets its samples of the followed run, in order of
  // arrival. With `needed_for_ready`, ready waits until it has a writer. Returns the reader (for
  // matched()), which lives as long as the collector.
  template <class PubSubType>
  const Reader<PubSubType>& Follow(const char* topic,
                                   QosPreset preset,
                                   Handler<typename PubSubType::type> add,
                                   bool needed_for_ready = false) {
    auto stream = std::make_unique<Followed<PubSubType>>(
        participant_, topic, preset, &wakeup_, std::move(add), needed_for_ready);
    const Reader<PubSubType>& reader = stream->reader;
    streams_.push_back(std::move(stream));
    return reader;
  }

  // Polls until hooks.done(), shutdown, or timeout_s (> 0) has passed (an error is logged); true
  // when done.
  bool Run(double timeout_s, const Hooks& hooks);

  // Acknowledges viewpoint `seq` of `robot` of the followed run.
  void Acknowledge(std::uint32_t robot, std::uint64_t seq) {
    acks_.Send(*run_.run_id(), robot, seq);
  }
  // Waits (at most 2 s) until the acknowledgements sent are received: before the process exits.
  void Flush() { acks_.WaitForAcknowledgments(std::chrono::milliseconds(2000)); }

  const RunFollower& run() const { return run_; }
  // For endpoints of the collector's own (e.g. a KeyframeAsker).
  Participant& participant() { return participant_; }

 private:
  struct Stream {
    virtual ~Stream() = default;
    virtual void Take(RunFollower& run) = 0;
    virtual void Replay(RunFollower& run) = 0;
    virtual int matched() const = 0;
    virtual bool latched() const = 0;
    bool needed_for_ready = false;
  };

  template <class PubSubType>
  struct Followed : Stream {
    using Sample = typename PubSubType::type;
    Followed(Participant& participant,
             const char* topic_name,
             QosPreset qos,
             Wakeup* wakeup,
             Handler<Sample> handler,
             bool needed)
        : reader(participant, topic_name, qos, wakeup),
          topic(topic_name),
          preset(qos),
          add(std::move(handler)) {
      needed_for_ready = needed;
    }
    void Take(RunFollower& run) override {
      std::vector<Sample> samples;
      reader.Take(&samples);
      for (const auto& s : samples) {
        if (run.Admit(s, &early, topic)) add(s);
      }
    }
    void Replay(RunFollower& run) override { run.Replay(&early, add); }
    int matched() const override { return reader.matched(); }
    bool latched() const override { return preset == QosPreset::kLatched; }

    Reader<PubSubType> reader;
    const char* topic;
    QosPreset preset;
    Handler<Sample> add;
    std::vector<Sample> early;  // of a run not announced yet
  };

  void Poll(const Hooks& hooks);

  Wakeup wakeup_;
  Participant participant_;
  Reader<msg::RunInfoPubSubType> run_info_;
  AckSender acks_;
  RunFollower run_;
  std::vector<std::unique_ptr<Stream>> streams_;
  bool ready_sent_ = false;
  ShutdownCallback on_shutdown_;
};

}  // namespace reloc::dds
