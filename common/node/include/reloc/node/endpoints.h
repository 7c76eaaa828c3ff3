#pragma once
// Typed writer and reader over a Participant. The reader's listener only counts and wakes the
// node's thread (Wakeup); samples are taken on the node's own thread with Take().

#include <atomic>
#include <chrono>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <vector>

#include "reloc/node/latency_log.h"
#include "reloc/node/participant.h"
#include "reloc/node/qos.h"
#include "reloc/node/wakeup.h"

namespace reloc::dds {

namespace internal {

class WriterListener : public eprosima::fastdds::dds::DataWriterListener {
 public:
  explicit WriterListener(EventWatchdog* watchdog) : watchdog_(watchdog) {}
  // The event thread ran this writer's deadline timer: a sign of life (event_watchdog.h).
  void on_offered_deadline_missed(
      eprosima::fastdds::dds::DataWriter*,
      const eprosima::fastdds::dds::OfferedDeadlineMissedStatus&) override {
    if (watchdog_ != nullptr) watchdog_->Pulse();
  }
  void on_publication_matched(
      eprosima::fastdds::dds::DataWriter*,
      const eprosima::fastdds::dds::PublicationMatchedStatus& info) override {
    matched_ = info.current_count;
  }
  int matched() const { return matched_; }

 private:
  EventWatchdog* watchdog_;
  std::atomic<int> matched_{0};
};

class ReaderListener : public eprosima::fastdds::dds::DataReaderListener {
 public:
  explicit ReaderListener(Wakeup* wakeup) : wakeup_(wakeup) {}
  void on_data_available(eprosima::fastdds::dds::DataReader*) override {
    if (wakeup_ != nullptr) wakeup_->Notify();
  }
  void on_subscription_matched(
      eprosima::fastdds::dds::DataReader*,
      const eprosima::fastdds::dds::SubscriptionMatchedStatus& info) override {
    matched_ = info.current_count;
    if (wakeup_ != nullptr) wakeup_->Notify();
  }
  void on_sample_lost(eprosima::fastdds::dds::DataReader*,
                      const eprosima::fastdds::dds::SampleLostStatus& status) override {
    lost_ = status.total_count;
  }
  int matched() const { return matched_; }
  int lost() const { return lost_; }

 private:
  Wakeup* wakeup_;
  std::atomic<int> matched_{0};
  std::atomic<int> lost_{0};
};

// `stream_history`: how many samples an unkeyed stream's writer keeps (kStream only).
eprosima::fastdds::dds::DataWriter* CreateWriter(
    Participant& participant,
    eprosima::fastdds::dds::Topic* topic,
    QosPreset preset,
    eprosima::fastdds::dds::DataWriterListener* listener,
    int stream_history);
eprosima::fastdds::dds::DataReader* CreateReader(
    Participant& participant,
    eprosima::fastdds::dds::Topic* topic,
    QosPreset preset,
    eprosima::fastdds::dds::DataReaderListener* listener);

// Writes, retrying while a full keep-all history blocks, until written or `keep_trying` is false;
// any other DDS failure is logged and returns false at once.
bool WriteBlocking(eprosima::fastdds::dds::DataWriter* writer,
                   void* sample,
                   const std::function<bool()>& keep_trying);

}  // namespace internal

template <class PubSubType>
class Writer {
 public:
  using Sample = typename PubSubType::type;

  // `stream_history` (kStream): the samples the writer keeps for late joiners and
  // retransmission; a full history blocks Write until the oldest is acknowledged. Fast DDS keeps
  // a buffer per slot as large as the largest sample it held, so a stream of large, growing
  // samples (the local map) should keep few.
  Writer(Participant& participant,
         const std::string& topic,
         QosPreset preset,
         int stream_history = kStreamWriterHistory)
      : participant_(participant),
        pulses_(preset == QosPreset::kStream),
        listener_(&participant.watchdog()),
        writer_(internal::CreateWriter(participant,
                                       participant.GetTopic<PubSubType>(topic),
                                       preset,
                                       &listener_,
                                       stream_history)) {}
  ~Writer() { participant_.publisher()->delete_datawriter(writer_); }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Publishes one sample; blocks while the history is full. False when `keep_trying` turned false
  // before the sample could be written.
  bool Write(
      const Sample& sample, const std::function<bool()>& keep_trying = [] { return true; }) {
    const bool written =
        internal::WriteBlocking(writer_, const_cast<Sample*>(&sample), keep_trying);
    // A completed stream write: a sign of life, and the start of this writer's deadline timer
    // (a latched write starts none: it must not arm the watchdog of a source that then only
    // waits, for consumers or their acknowledgements).
    if (written && pulses_) participant_.watchdog().Pulse();
    return written;
  }

  // Waits until every matched reader acknowledged every sample written so far.
  bool WaitForAcknowledgments(std::chrono::milliseconds timeout) {
    const auto seconds = std::chrono::duration<double>(timeout).count();
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(seconds)) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

  int matched() const { return listener_.matched(); }

 private:
  Participant& participant_;
  bool pulses_;
  internal::WriterListener listener_;
  eprosima::fastdds::dds::DataWriter* writer_;
};

template <class PubSubType>
class Reader {
 public:
  using Sample = typename PubSubType::type;

  // `wakeup` (may be null) is notified whenever data arrives or a writer (un)matches.
  Reader(Participant& participant, const std::string& topic, QosPreset preset, Wakeup* wakeup)
      : participant_(participant),
        listener_(wakeup),
        reader_(internal::CreateReader(
            participant, participant.GetTopic<PubSubType>(topic), preset, &listener_)) {}
  ~Reader() { participant_.subscriber()->delete_datareader(reader_); }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  // Takes the valid samples now available, in reception order, up to `max` (what the reader can
  // hold: samples that keep arriving while it takes wait for the next call, so that a flood
  // cannot keep one call going), and appends them to `out`.
  std::size_t Take(std::vector<Sample>* out, std::size_t max = kStreamReaderLimit) {
    std::size_t taken = 0;
    Sample sample;
    eprosima::fastdds::dds::SampleInfo info;
    for (std::size_t n = 0; n < max && reader_->take_next_sample(&sample, &info) ==
                                           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
         ++n) {
      if (!info.valid_data) continue;
      if (latency_ != nullptr) {
        latency_->Add(info.reception_timestamp.to_ns() - info.source_timestamp.to_ns());
      }
      out->push_back(std::move(sample));
      sample = Sample();
      ++taken;
    }
    return taken;
  }

  int matched() const { return listener_.matched(); }
  int lost() const { return listener_.lost(); }
  // Records every taken sample's delivery latency into `log` (nullptr: off).
  void set_latency_log(LatencyLog* log) { latency_ = log; }

 private:
  Participant& participant_;
  LatencyLog* latency_ = nullptr;
  internal::ReaderListener listener_;
  eprosima::fastdds::dds::DataReader* reader_;
};

}  // namespace reloc::dds
