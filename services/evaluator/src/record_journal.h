#pragma once
// The evaluator's journal (OUT/journal.bin, a sample file): the run's RunInfo, then every ground
// truth and estimate taken into the record, in arrival order, flushed before the viewpoints they
// complete are acknowledged. A restarted evaluator of the same run replays it, so its record
// loses nothing it acknowledged (what came after is still in the writers' histories, which the
// source's lockstep window keeps within reach). A write error turns the journal off (logged):
// the record goes on in memory.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "EstimatePubSubTypes.h"
#include "GroundTruthPubSubTypes.h"
#include "RunInfoPubSubTypes.h"
#include "reloc/node/sample_file.h"

namespace reloc::evaluation {

class RecordJournal {
 public:
  // Loads what `path` holds from an earlier evaluator, if anything (read up to its damage).
  explicit RecordJournal(std::string path);

  // Starts the journal of `info`'s run. When the loaded journal is of the same run, its samples
  // are handed to `truth` and `estimate` first (not journaled again) and the file continues;
  // otherwise it is started over.
  void Begin(const msg::RunInfo& info,
             const std::function<void(const msg::GroundTruth&)>& truth,
             const std::function<void(const msg::Estimate&)>& estimate);
  void Add(const msg::GroundTruth& truth);
  void Add(const msg::Estimate& estimate);
  // Hands what was added to the kernel; before acknowledging.
  void Flush();

 private:
  enum Tag : std::uint32_t { kRunInfo = 1, kTruth = 2, kEstimate = 3 };

  template <class PubSubType>
  void Write(Tag tag, const typename PubSubType::type& sample);
  void Off();

  std::string path_;
  std::vector<dds::SampleRecord> loaded_;  // until the run is known
  std::uint64_t loaded_run_ = 0;
  std::unique_ptr<dds::SampleFileWriter> writer_;
  bool dirty_ = false;
  bool replaying_ = false;
};

}  // namespace reloc::evaluation
