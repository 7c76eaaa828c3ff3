#include "reloc/node/collector.h"

#include "reloc/node/stage_loop.h"
#include "reloc/node/topics.h"

namespace reloc::dds {

Collector::Collector(const std::string& participant_name,
                     const CommonOptions& common,
                     const std::string& consumer)
    : participant_(participant_name, common.domain, DdsSettingsOf(common)),
      run_info_(participant_, topics::kRunInfo, QosPreset::kLatched, &wakeup_),
      acks_(participant_, consumer),
      on_shutdown_([this] { wakeup_.Notify(); }) {}

bool Collector::Run(double timeout_s, const Hooks& hooks) {
  return RunUntilDone(
      wakeup_, timeout_s, [&] { Poll(hooks); }, hooks.done, hooks.progress);
}

void Collector::Poll(const Hooks& hooks) {
  std::vector<msg::RunInfo> infos;
  run_info_.Take(&infos);
  for (const auto& info : infos) {
    const bool starts = run_.OnRunInfo(info);
    if (info.header().run_id() != *run_.run_id()) continue;  // an earlier run's
    if (starts) ready_sent_ = false;
    hooks.run_info(info, starts);
    if (!starts) continue;
    for (auto& stream : streams_) stream->Replay(run_);
  }
  for (auto& stream : streams_) {
    if (stream->latched()) stream->Take(run_);
  }
  if (!run_.run_id()) return;
  if (!ready_sent_) {
    bool ready = true;
    for (const auto& stream : streams_) {
      ready = ready && (!stream->needed_for_ready || stream->matched() > 0);
    }
    if (ready) {
      acks_.SendReady(*run_.run_id());
      ready_sent_ = true;
    }
  }
  for (auto& stream : streams_) {
    if (!stream->latched()) stream->Take(run_);
  }
  hooks.after_samples();
}

}  // namespace reloc::dds
