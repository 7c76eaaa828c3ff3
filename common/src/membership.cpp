#include "reloc/common/membership.h"

#include <algorithm>

namespace reloc {

std::uint64_t RendezvousWeight(const std::string& member, std::uint32_t robot) {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a 64
  const auto mix_byte = [&h](unsigned char byte) {
    h ^= byte;
    h *= 1099511628211ull;
  };
  for (const char c : member) mix_byte(static_cast<unsigned char>(c));
  mix_byte(0);
  for (int i = 0; i < 4; ++i) mix_byte(static_cast<unsigned char>(robot >> (8 * i)));
  // splitmix64's finaliser: FNV alone leaves neighbouring robots' weights correlated.
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ull;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebull;
  h ^= h >> 31;
  return h;
}

std::string RendezvousOwner(std::uint32_t robot, const std::vector<std::string>& members) {
  std::string best;
  std::uint64_t best_weight = 0;
  for (const auto& member : members) {
    const std::uint64_t w = RendezvousWeight(member, robot);
    if (best.empty() || w > best_weight || (w == best_weight && member < best)) {
      best = member;
      best_weight = w;
    }
  }
  return best;
}

Membership::Membership(std::string self, double timeout_s)
    : self_(std::move(self)), timeout_s_(timeout_s), live_{self_} {}

void Membership::Heard(const std::string& member, double now_s) {
  if (member == self_) return;
  auto& last = last_heard_[member];
  if (now_s > last) last = now_s;
}

const std::vector<std::string>& Membership::Update(double now_s) {
  live_.clear();
  for (auto it = last_heard_.begin(); it != last_heard_.end();) {
    if (now_s - it->second > timeout_s_) {
      it = last_heard_.erase(it);
    } else {
      live_.push_back(it->first);
      ++it;
    }
  }
  live_.push_back(self_);
  std::sort(live_.begin(), live_.end());
  return live_;
}

}  // namespace reloc
