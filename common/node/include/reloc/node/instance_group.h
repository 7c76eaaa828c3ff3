#pragma once
// The instances of one stage scaled out (reloc/common/membership.h) over DDS: each instance
// publishes a heartbeat on the `member` topic every beat_s and hears the others'; the robots of a
// run are shared by rendezvous hashing over the members heard within timeout_s (a killed
// instance's robots move to the others after that long). A stage without an instance name is a
// group of one: it owns every robot and sends nothing.

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "MemberPubSubTypes.h"
#include "reloc/common/membership.h"
#include "reloc/node/endpoints.h"
#include "reloc/node/wakeup.h"

namespace reloc::dds {

class InstanceGroup {
 public:
  static constexpr double kBeatS = 0.2;
  // Long enough for a busy instance: a stage beats between samples too (Beat), but one viewpoint
  // of a big map, or a run's cores being built, can hold its thread for a while.
  static constexpr double kTimeoutS = 2.0;

  // `role`: the stage's lockstep consumer name; `instance`: this instance's name, unique among
  // the role's (empty: a group of one).
  InstanceGroup(Participant& participant,
                const std::string& role,
                const std::string& instance,
                Wakeup* wakeup);

  // Beats when due and takes the heartbeats that came; true (and logged) when the live members
  // changed.
  bool Poll();
  // Sends the heartbeat if it is due, nothing else: for a stage's long loops.
  void Beat();
  // What this instance handles now (sent with its heartbeats): `robots` of the `of` robots of run
  // `run_id`; logged, saying `when`.
  void Claim(const char* when,
             std::uint64_t run_id,
             std::vector<std::uint32_t> robots,
             std::size_t of);
  // Robots of this instance's claim that a live other instance claims too (views that differ
  // for a moment, or two instances of one name): counted by Poll, each time it begins.
  std::uint64_t contested() const { return contested_; }
  bool Owns(std::uint32_t robot) const { return !scaled() || membership_.Owns(robot); }
  bool scaled() const { return writer_ != nullptr; }
  std::size_t size() const { return membership_.live().size(); }
  // "hybrid-a, hybrid-b"
  std::string Members() const;
  // Shares a run's robots: `lanes` maps each robot to its state, whose `owned` says whether this
  // instance handles it; each robot it gains gets `take_over(robot, lane)` first. Logs and claims
  // what it handles (saying `when`).
  template <class Lanes, class TakeOver>
  void Share(const char* when, std::uint64_t run_id, Lanes& lanes, const TakeOver& take_over) {
    std::vector<std::uint32_t> owned;
    for (auto& [robot, lane] : lanes) {
      const bool owns = Owns(robot);
      if (owns && !lane.owned) take_over(robot, lane);
      lane.owned = owns;
      if (owns) owned.push_back(robot);
    }
    Claim(when, run_id, std::move(owned), lanes.size());
  }
  // Heartbeats of another role's instance on the topic, ignored.
  std::uint64_t other_roles() const { return other_roles_; }

 private:
  using Clock = std::chrono::steady_clock;
  double Now() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

  std::string role_;
  Membership membership_;
  std::unique_ptr<Writer<msg::MemberPubSubType>> writer_;
  std::unique_ptr<Reader<msg::MemberPubSubType>> reader_;
  const Clock::time_point start_ = Clock::now();
  double next_beat_s_ = 0.0;
  std::uint64_t beats_ = 0;
  std::uint64_t other_roles_ = 0;
  std::uint64_t run_id_ = 0;
  std::vector<std::uint32_t> claim_;
  const std::uint64_t incarnation_;
  // The newest heartbeat of each other process of the role (by name and incarnation).
  std::map<std::pair<std::string, std::uint64_t>, msg::Member> others_;
  std::map<std::pair<std::string, std::uint64_t>, double> others_heard_;
  std::set<std::uint32_t> contested_now_;
  std::uint64_t contested_ = 0;
};

}  // namespace reloc::dds
