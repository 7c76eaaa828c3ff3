#include "reloc/node/instance_group.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <vector>

#include "reloc/common/rng.h"
#include "reloc/node/shutdown.h"
#include "reloc/node/topics.h"

namespace reloc::dds {

InstanceGroup::InstanceGroup(Participant& participant,
                             const std::string& role,
                             const std::string& instance,
                             Wakeup* wakeup)
    : role_(role),
      membership_(instance.empty() ? role : instance, kTimeoutS),
      incarnation_(NewRandomId()) {
  if (instance.empty()) return;
  writer_ = std::make_unique<Writer<msg::MemberPubSubType>>(
      participant, topics::kMember, QosPreset::kLatched);
  reader_ = std::make_unique<Reader<msg::MemberPubSubType>>(
      participant, topics::kMember, QosPreset::kLatched, wakeup);
}

void InstanceGroup::Beat() {
  if (!scaled()) return;
  const double now = Now();
  if (now < next_beat_s_) return;
  msg::Member beat;
  beat.instance(membership_.self());
  beat.incarnation(incarnation_);
  beat.role(role_);
  beat.beat(++beats_);
  beat.run_id(run_id_);
  beat.robots(claim_);
  writer_->Write(beat, [] { return !ShutdownRequested(); });
  next_beat_s_ = now + kBeatS;
}

bool InstanceGroup::Poll() {
  if (!scaled()) return false;
  Beat();
  const double now = Now();
  std::vector<msg::Member> heard;
  reader_->Take(&heard);
  for (const auto& m : heard) {
    if (m.role() != role_) {
      ++other_roles_;
      continue;
    }
    if (m.instance() == membership_.self() && m.incarnation() == incarnation_) continue;
    membership_.Heard(m.instance(), now);
    const auto key = std::make_pair(m.instance(), m.incarnation());
    if (m.instance() == membership_.self() && others_.count(key) == 0) {
      spdlog::error("another process runs as instance '{}' of '{}': instance names must differ",
                    m.instance(),
                    role_);
    }
    others_[key] = m;
    others_heard_[key] = now;
  }
  const std::vector<std::string> before = membership_.live();
  const bool changed = membership_.Update(now) != before;
  if (changed) spdlog::info("instances of '{}': {}", role_, Members());
  // Claims of this run's robots by another live process that this one claims too.
  std::set<std::uint32_t> contested;
  for (auto it = others_.begin(); it != others_.end();) {
    if (now - others_heard_[it->first] > kTimeoutS) {
      others_heard_.erase(it->first);
      it = others_.erase(it);
      continue;
    }
    if (run_id_ != 0 && it->second.run_id() == run_id_) {
      for (const auto robot : it->second.robots()) {
        if (std::find(claim_.begin(), claim_.end(), robot) != claim_.end()) {
          contested.insert(robot);
        }
      }
    }
    ++it;
  }
  for (const auto robot : contested) {
    if (contested_now_.count(robot) == 0) {
      ++contested_;
      spdlog::warn("robot {}: claimed by another instance of '{}' too (instances: {})",
                   robot,
                   role_,
                   Members());
    }
  }
  contested_now_ = std::move(contested);
  return changed;
}

void InstanceGroup::Claim(const char* when,
                          std::uint64_t run_id,
                          std::vector<std::uint32_t> robots,
                          std::size_t of) {
  spdlog::info("{}: {} of {} robots here ({}); instances: {}",
               when,
               robots.size(),
               of,
               fmt::join(robots, ", "),
               Members());
  run_id_ = run_id;
  claim_ = std::move(robots);
  next_beat_s_ = 0.0;  // say it at once
}

std::string InstanceGroup::Members() const {
  return fmt::format("{}", fmt::join(membership_.live(), ", "));
}

}  // namespace reloc::dds
