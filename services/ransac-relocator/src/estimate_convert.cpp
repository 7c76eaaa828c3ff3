#include "reloc/relocator/estimate_convert.h"

#include "reloc/node/convert.h"

namespace reloc::relocator {

msg::Estimate ToIdl(const RelocatorEstimate& e, const std::string& scheme) {
  msg::Estimate out;
  out.scheme(scheme);
  out.header(reloc::ToIdl(e.stamp));
  out.state(static_cast<msg::RelocationState>(static_cast<std::uint8_t>(e.state)));
  out.valid(e.valid);
  out.global_from_local(reloc::ToIdl(e.global_from_local));
  out.raw_global_from_local(reloc::ToIdl(e.raw_global_from_local));
  out.robot_in_global(reloc::ToIdl(e.robot_in_global));
  out.best_ratio(e.best_ratio);
  out.best_preference(e.best_preference);
  out.false_alarms(e.false_alarms);
  out.best_inliers(e.best_inliers);
  out.best_scorings(e.best_scorings);
  out.refined_inliers(e.refined_inliers);
  out.best_id(e.best_id);
  out.hypotheses(static_cast<std::uint32_t>(e.hypotheses));
  out.features(static_cast<std::uint32_t>(e.features));
  out.new_features(static_cast<std::uint32_t>(e.new_features));
  out.queued_features(static_cast<std::uint32_t>(e.queued_features));
  out.new_hypotheses(static_cast<std::uint32_t>(e.new_hypotheses));
  out.pairs_scored(static_cast<std::uint32_t>(e.pairs_scored));
  out.generation_ms(e.generation_ms);
  out.compute_ms(e.compute_ms);
  out.group_sizes(e.group_sizes);
  out.group_draws(e.group_draws);
  return out;
}

RelocatorEstimate FromIdl(const msg::Estimate& m) {
  RelocatorEstimate e;
  e.stamp = reloc::FromIdl(m.header());
  e.state = static_cast<RelocationState>(static_cast<std::uint8_t>(m.state()));
  e.valid = m.valid();
  e.global_from_local = reloc::FromIdl(m.global_from_local());
  e.raw_global_from_local = reloc::FromIdl(m.raw_global_from_local());
  e.robot_in_global = reloc::FromIdl(m.robot_in_global());
  e.best_ratio = m.best_ratio();
  e.best_preference = m.best_preference();
  e.false_alarms = m.false_alarms();
  e.best_inliers = m.best_inliers();
  e.best_scorings = m.best_scorings();
  e.refined_inliers = m.refined_inliers();
  e.best_id = m.best_id();
  e.hypotheses = m.hypotheses();
  e.features = m.features();
  e.new_features = m.new_features();
  e.queued_features = m.queued_features();
  e.new_hypotheses = m.new_hypotheses();
  e.pairs_scored = m.pairs_scored();
  e.generation_ms = m.generation_ms();
  e.compute_ms = m.compute_ms();
  e.group_sizes = m.group_sizes();
  e.group_draws = m.group_draws();
  return e;
}

}  // namespace reloc::relocator
