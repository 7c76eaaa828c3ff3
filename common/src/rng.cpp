#include "reloc/common/rng.h"

namespace reloc {

std::uint64_t StableHash(std::string_view text) {
  std::uint64_t hash = 14695981039346656037ull;
  for (const unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  return hash;
}

RandomStream MakeRandomStream(std::uint64_t scenario_seed, std::string_view stream_name) {
  const std::uint64_t name_hash = StableHash(stream_name);
  std::seed_seq seq{static_cast<std::uint32_t>(scenario_seed),
                    static_cast<std::uint32_t>(scenario_seed >> 32),
                    static_cast<std::uint32_t>(name_hash),
                    static_cast<std::uint32_t>(name_hash >> 32)};
  return RandomStream(seq);
}

std::uint64_t NewRandomId() {
  std::random_device device;
  return (static_cast<std::uint64_t>(device()) << 32) ^ device();
}

}  // namespace reloc
