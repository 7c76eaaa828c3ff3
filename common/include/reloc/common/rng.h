#pragma once
// Random streams. Every random draw of every stage comes from a stream seeded by
// (scenario seed, stream name), so that the same scenario gives the same numbers in any process
// layout, and adding draws to one stream never shifts another.

#include <cstdint>
#include <random>
#include <string_view>

namespace reloc {

using RandomStream = std::mt19937_64;

// 64-bit FNV-1a: a stable hash of the stream name (std::hash is not stable across builds).
std::uint64_t StableHash(std::string_view text);

RandomStream MakeRandomStream(std::uint64_t scenario_seed, std::string_view stream_name);

// A 64-bit identifier from the system's entropy source, not from any seed: a run id, a local
// map id, new in every process that makes one (never reproducible, on purpose).
std::uint64_t NewRandomId();

}  // namespace reloc
