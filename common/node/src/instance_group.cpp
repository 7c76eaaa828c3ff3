#include "reloc/node/instance_group.h"

#include <fmt/format.h>

#include <vector>

#include "reloc/node/shutdown.h"
#include "reloc/node/topics.h"

namespace reloc::dds {

InstanceGroup::InstanceGroup(Participant& participant,
                             const std::string& role,
                             const std::string& instance,
                             Wakeup* wakeup)
    : role_(role), membership_(instance.empty() ? role : instance, kTimeoutS) {
  if (instance.empty()) return;
  writer_ = std::make_unique<Writer<msg::MemberPubSubType>>(
      participant, topics::kMember, QosPreset::kLatched);
  reader_ = std::make_unique<Reader<msg::MemberPubSubType>>(
      participant, topics::kMember, QosPreset::kLatched, wakeup);
}

bool InstanceGroup::Poll() {
  if (!scaled()) return false;
  const double now = Now();
  if (now >= next_beat_s_) {
    msg::Member beat;
    beat.instance(membership_.self());
    beat.role(role_);
    beat.beat(++beats_);
    writer_->Write(beat, [] { return !ShutdownRequested(); });
    next_beat_s_ = now + kBeatS;
  }
  std::vector<msg::Member> heard;
  reader_->Take(&heard);
  for (const auto& m : heard) {
    if (m.role() != role_) {
      ++other_roles_;
      continue;
    }
    membership_.Heard(m.instance(), now);
  }
  const std::vector<std::string> before = membership_.live();
  return membership_.Update(now) != before;
}

std::string InstanceGroup::Members() const {
  return fmt::format("{}", fmt::join(membership_.live(), ", "));
}

}  // namespace reloc::dds
