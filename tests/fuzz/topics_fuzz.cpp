// Fuzz target: every topic type's deserialization from bytes off the wire (what a DataReader does
// with a peer's payload) and its conversion to the core type (reloc/node/convert.h and the
// relocator's estimate conversion; a global map part through the assembler, map_parts.h; a member
// heartbeat through the membership, reloc/common/membership.h; a keyframe request as it is). The
// first byte picks the type, the rest is the payload (encapsulation header, then CDR). A payload
// that is not a sample must be refused, not crash or exhaust memory; a sample must convert, and its
// conversion must convert back and serialize.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <cstring>

#include "AckPubSubTypes.h"
#include "EstimatePubSubTypes.h"
#include "FeaturesPubSubTypes.h"
#include "GlobalMapPubSubTypes.h"
#include "GroundTruthPubSubTypes.h"
#include "KeyframeRequestPubSubTypes.h"
#include "LocalMapPubSubTypes.h"
#include "MemberPubSubTypes.h"
#include "OdometryPubSubTypes.h"
#include "RunInfoPubSubTypes.h"
#include "ScanPubSubTypes.h"
#include "reloc/common/membership.h"
#include "reloc/node/convert.h"
#include "reloc/node/map_parts.h"

namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

template <class PubSubType>
bool Deserialize(const std::uint8_t* data, std::size_t size, typename PubSubType::type* sample) {
  PubSubType type;
  SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  try {
    return type.deserialize(&payload, sample);
  } catch (...) {  // Fast CDR throws when a field runs past the payload
    return false;
  }
}

template <class PubSubType>
void Serialize(const typename PubSubType::type& sample) {
  PubSubType type;
  auto* data = const_cast<typename PubSubType::type*>(&sample);
  SerializedPayload_t payload(type.getSerializedSizeProvider(data)());
  if (!type.serialize(data, &payload)) __builtin_trap();  // a sample we made must serialize
}

// Deserializes as PubSubType; a sample goes through `convert` (core type and back).
template <class PubSubType, class Convert>
void Check(const std::uint8_t* data, std::size_t size, const Convert& convert) {
  typename PubSubType::type sample;
  if (!Deserialize<PubSubType>(data, size, &sample)) return;
  Serialize<PubSubType>(convert(sample));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t which = data[0] % 12;
  ++data;
  --size;
  namespace msg = reloc::msg;
  switch (which) {
    case 0:
      Check<msg::RunInfoPubSubType>(
          data, size, [](const msg::RunInfo& s) { return reloc::ToIdl(reloc::FromIdl(s)); });
      break;
    case 1:
      Check<msg::OdometryPubSubType>(
          data, size, [](const msg::Odometry& s) { return reloc::ToIdl(reloc::FromIdl(s)); });
      break;
    case 2:
      Check<msg::ScanPubSubType>(
          data, size, [](const msg::Scan& s) { return reloc::ToIdl(reloc::FromIdl(s)); });
      break;
    case 3:
      Check<msg::GroundTruthPubSubType>(
          data, size, [](const msg::GroundTruth& s) { return reloc::ToIdl(reloc::FromIdl(s)); });
      break;
    case 4:
      Check<msg::GlobalMapPubSubType>(
          data, size, [](const msg::GlobalMap& s) { return reloc::ToIdl(reloc::FromIdl(s)); });
      break;
    case 5:
      Check<msg::FeaturesPubSubType>(
          data, size, [](const msg::Features& s) { return reloc::ToIdl(reloc::FromIdl(s)); });
      break;
    case 6:
      Check<msg::LocalMapPubSubType>(data, size, [](const msg::LocalMap& s) {
        return reloc::ToIdl(reloc::FromIdl(s), reloc::DeltaOf(s));
      });
      break;
    case 7:
      Check<msg::EstimatePubSubType>(data, size, [](const msg::Estimate& s) {
        return reloc::ToIdl(reloc::FromIdl(s), s.scheme());
      });
      break;
    case 9:
      // A part goes through the assembler (refused, held, or whole) and the map back into parts.
      Check<msg::GlobalMapPartPubSubType>(data, size, [](const msg::GlobalMapPart& s) {
        reloc::dds::MapAssembler assembler;
        if (!assembler.Add(s).empty()) return s;
        const auto whole = assembler.TakeWhole(s.header().run_id());
        return whole ? reloc::dds::SplitMap(*whole, s.landmarks().size() + 1).front() : s;
      });
      break;
    case 10:
      // A heartbeat goes through the membership and the robots' rendezvous owners.
      Check<msg::MemberPubSubType>(data, size, [](const msg::Member& s) {
        reloc::Membership membership("self", 1.0);
        membership.Heard(s.instance(), 0.5);
        membership.Update(1.0);
        for (const auto robot : s.robots()) {
          if (reloc::RendezvousOwner(robot, membership.live()).empty()) __builtin_trap();
        }
        return s;
      });
      break;
    case 11:
      Check<msg::KeyframeRequestPubSubType>(
          data, size, [](const msg::KeyframeRequest& s) { return s; });
      break;
    default:
      Check<msg::AckPubSubType>(data, size, [](const msg::Ack& s) { return s; });
      break;
  }
  return 0;
}
