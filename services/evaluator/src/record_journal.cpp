#include "record_journal.h"

#include <spdlog/spdlog.h>

#include <filesystem>

namespace reloc::evaluation {

RecordJournal::RecordJournal(std::string path) : path_(std::move(path)) {
  if (!std::filesystem::exists(path_)) return;
  dds::SampleFileReader reader(path_);
  dds::SampleRecord record;
  while (reader.Next(&record)) loaded_.push_back(record);
  if (!reader.error().empty()) spdlog::warn("journal: {}", reader.error());
  msg::RunInfo info;
  if (loaded_.empty() || loaded_.front().tag != kRunInfo ||
      !dds::SampleFileReader::Decode<msg::RunInfoPubSubType>(loaded_.front(), &info)) {
    spdlog::warn("journal {}: no run description at its start; not used", path_);
    loaded_.clear();
    return;
  }
  loaded_run_ = info.header().run_id();
  spdlog::info("journal {}: run {:016x}, {} samples", path_, loaded_run_, loaded_.size() - 1);
}

void RecordJournal::Begin(const msg::RunInfo& info,
                          const std::function<void(const msg::GroundTruth&)>& truth,
                          const std::function<void(const msg::Estimate&)>& estimate) {
  const bool same_run = !loaded_.empty() && loaded_run_ == info.header().run_id();
  std::filesystem::create_directories(std::filesystem::path(path_).parent_path());
  writer_ = std::make_unique<dds::SampleFileWriter>(path_, same_run);
  if (!writer_->ok()) Off();
  if (!same_run) {
    if (!loaded_.empty()) {
      spdlog::info("journal of run {:016x} replaced (this is run {:016x})",
                   loaded_run_,
                   info.header().run_id());
    }
    loaded_.clear();
    Write<msg::RunInfoPubSubType>(kRunInfo, info);
    return;
  }
  replaying_ = true;
  std::uint64_t rejected = 0;
  for (std::size_t i = 1; i < loaded_.size(); ++i) {
    msg::GroundTruth t;
    msg::Estimate e;
    if (loaded_[i].tag == kTruth &&
        dds::SampleFileReader::Decode<msg::GroundTruthPubSubType>(loaded_[i], &t)) {
      truth(t);
    } else if (loaded_[i].tag == kEstimate &&
               dds::SampleFileReader::Decode<msg::EstimatePubSubType>(loaded_[i], &e)) {
      estimate(e);
    } else {
      ++rejected;
    }
  }
  replaying_ = false;
  if (rejected > 0) spdlog::warn("journal: {} records not understood, skipped", rejected);
  spdlog::info("continuing the record of run {:016x} from its journal ({} samples)",
               loaded_run_,
               loaded_.size() - 1 - rejected);
  loaded_.clear();
}

void RecordJournal::Add(const msg::GroundTruth& truth) {
  Write<msg::GroundTruthPubSubType>(kTruth, truth);
}

void RecordJournal::Add(const msg::Estimate& estimate) {
  Write<msg::EstimatePubSubType>(kEstimate, estimate);
}

template <class PubSubType>
void RecordJournal::Write(Tag tag, const typename PubSubType::type& sample) {
  if (!writer_ || replaying_) return;
  if (!writer_->Write<PubSubType>(tag, sample)) return Off();
  dirty_ = true;
}

void RecordJournal::Flush() {
  if (!writer_ || !dirty_) return;
  if (!writer_->Flush()) Off();
  dirty_ = false;
}

void RecordJournal::Off() {
  spdlog::error("journal: {}; the record is kept in memory only", writer_->error());
  writer_.reset();
}

}  // namespace reloc::evaluation
