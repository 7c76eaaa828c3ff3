#pragma once
// A stage scaled out: K instances of one stage (a role, e.g. "hybrid") share a run's robots. Each
// instance hears the others' heartbeats (a topic, in the node) and keeps the members it heard
// within the timeout; every robot belongs to the live member of highest rendezvous weight
// (Thaler and Ravishankar's highest-random-weight hashing): every instance that has the same view
// computes the same owner without talking, adding or losing a member moves only the robots it
// gains or had, and no central assignment is needed. Plain data, no middleware, no clock of its
// own: the caller passes the time.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace reloc {

// The rendezvous weight of (member, robot): a 64-bit mix of FNV-1a over the name and the robot,
// the same in every process and build.
std::uint64_t RendezvousWeight(const std::string& member, std::uint32_t robot);

// The member of highest weight for `robot` (ties: the smaller name); empty when there is none.
std::string RendezvousOwner(std::uint32_t robot, const std::vector<std::string>& members);

class Membership {
 public:
  // `self`: this instance (always live); `timeout_s`: a member not heard for longer has left.
  Membership(std::string self, double timeout_s);

  // A heartbeat of `member` at time `now_s` (any clock, the same for every call).
  void Heard(const std::string& member, double now_s);
  // The live members at `now_s`, in name order, self included; forgets the others.
  const std::vector<std::string>& Update(double now_s);
  const std::vector<std::string>& live() const { return live_; }
  const std::string& self() const { return self_; }
  bool Owns(std::uint32_t robot) const { return RendezvousOwner(robot, live_) == self_; }

 private:
  std::string self_;
  double timeout_s_;
  std::map<std::string, double> last_heard_;
  std::vector<std::string> live_;
};

}  // namespace reloc
