#pragma once
// RelocatorEstimate <-> the `estimate` topic's IDL type (the node publishes, the evaluator and
// tests read).

#include <string>

#include "Estimate.h"
#include "reloc/relocator/incremental_ransac.h"

namespace reloc::relocator {

msg::Estimate ToIdl(const RelocatorEstimate& estimate, const std::string& scheme);
RelocatorEstimate FromIdl(const msg::Estimate& estimate);

}  // namespace reloc::relocator
