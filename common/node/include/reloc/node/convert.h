#pragma once
// Conversions between core types (reloc/common/types.h, estimate.h) and IDL topic types
// (idl/*.idl).
// Each pair round-trips exactly; tests/unit/convert_test.cpp holds them to it.

#include <string>

#include "Estimate.h"
#include "Features.h"
#include "GlobalMap.h"
#include "GroundTruth.h"
#include "LocalMap.h"
#include "Odometry.h"
#include "RunInfo.h"
#include "Scan.h"
#include "reloc/common/estimate.h"
#include "reloc/common/local_map_delta.h"
#include "reloc/common/types.h"

namespace reloc {

msg::Header ToIdl(const StampedSeq& stamp);
StampedSeq FromIdl(const msg::Header& header);

msg::Pose2 ToIdl(const Pose2& pose);
Pose2 FromIdl(const msg::Pose2& pose);

msg::Odometry ToIdl(const OdometryStep& odometry);
OdometryStep FromIdl(const msg::Odometry& odometry);

msg::Scan ToIdl(const Scan& scan);
Scan FromIdl(const msg::Scan& scan);

msg::Features ToIdl(const Features& features);
Features FromIdl(const msg::Features& features);

// A whole map (ToIdl(map)), or what a LocalMapEncoder sends with its delta fields.
msg::LocalMap ToIdl(const LocalMap& map);
msg::LocalMap ToIdl(const LocalMap& map, const LocalMapDelta& delta);
LocalMap FromIdl(const msg::LocalMap& map);  // the features as sent (whole or changed)
LocalMapDelta DeltaOf(const msg::LocalMap& map);

msg::GroundTruth ToIdl(const GroundTruth& truth);
GroundTruth FromIdl(const msg::GroundTruth& truth);

msg::GlobalMap ToIdl(const GlobalMap& map);
GlobalMap FromIdl(const msg::GlobalMap& map);

msg::RunInfo ToIdl(const RunInfo& info);
RunInfo FromIdl(const msg::RunInfo& info);

// The estimate topic is keyed by the relocator's name (`scheme`); the core's diagnostics that it
// does not carry (estimate.h) come back as their defaults.
msg::Estimate ToIdl(const Estimate& estimate, const std::string& scheme);
Estimate FromIdl(const msg::Estimate& estimate);

}  // namespace reloc
