#pragma once
// Topic names of the pipeline (DESIGN.md, "Processes and topics"). Each has one IDL type.

namespace reloc::topics {

inline constexpr const char* kRunInfo = "run_info";          // reloc::msg::RunInfo, latched
inline constexpr const char* kOdometry = "odometry";         // reloc::msg::Odometry, stream
inline constexpr const char* kScan = "scan";                 // reloc::msg::Scan, stream
inline constexpr const char* kGroundTruth = "ground_truth";  // reloc::msg::GroundTruth, stream
inline constexpr const char* kGlobalMap = "global_map";      // reloc::msg::GlobalMapPart, latched
inline constexpr const char* kFeatures = "features";         // reloc::msg::Features, stream
inline constexpr const char* kLocalMap = "local_map";        // reloc::msg::LocalMap, stream
inline constexpr const char* kEstimate = "estimate";         // reloc::msg::Estimate, stream
inline constexpr const char* kAck = "ack";                   // reloc::msg::Ack, stream
inline constexpr const char* kMember = "member";             // reloc::msg::Member, latched
// reloc::msg::KeyframeRequest, stream
inline constexpr const char* kKeyframeRequest = "keyframe_request";

}  // namespace reloc::topics
