#pragma once
// The order rules of incremental RANSAC (the paper's section III-D): in which order a viewpoint
// spends its budget of N_p (hypothesis, feature) pairs. One rule per file (src/order_*.cpp):
// hybrid (the paper's preference groups), depth-first, breadth-first, exhaustive. A rule sees the
// relocator's state through ScoringContext and keeps only its own bookkeeping (which hypothesis
// or feature it is on); IncrementalRansac owns one, made by MakeOrderRule from the scenario. A new
// rule is another OrderRule and a case in MakeOrderRule. No DDS.

#include <cstdint>
#include <memory>
#include <vector>

#include "reloc/common/rng.h"
#include "scenario.pb.h"

namespace reloc {
struct Estimate;
}  // namespace reloc

namespace reloc::relocator {

// The relocator's state as the order rules see it: hypotheses 0 .. hypothesis_count() - 1 in
// creation order, features by slot, arrivals (feature slots in arrival order).
class ScoringContext {
 public:
  virtual ~ScoringContext() = default;
  virtual const config::Relocator& options() const = 0;
  virtual std::uint32_t hypothesis_count() const = 0;
  virtual std::uint32_t arrived_count() const = 0;
  virtual std::uint32_t arrived(std::uint32_t k) const = 0;  // the k-th arrival's slot
  virtual bool active(std::uint32_t slot) const = 0;         // in the current local map
  // Hypothesis h's walk through the arrivals in order: the next one it examines (depth-first and
  // exhaustive advance it; the hybrid's cursor walks through NextFeature).
  virtual std::uint32_t& walk(std::uint32_t h) = 0;
  // Feature `slot`'s walk through the hypotheses (breadth-first): hypotheses [0, it) are done.
  virtual std::uint32_t& next_hypothesis(std::uint32_t slot) = 0;
  // Scores (h, slot) if informative; whether it was scored. `group`: the hybrid's planned group
  // (the trace records it), -1 otherwise.
  virtual bool TryPair(std::uint32_t h, std::uint32_t slot, std::int32_t group) = 0;
  // The hybrid's feature for h (its feature choice), or -1 when h has no informative one left.
  virtual int NextFeature(std::uint32_t h) = 0;
  // The hybrid's preference groups (members per group, best last) at this viewpoint.
  virtual const std::vector<std::vector<std::uint32_t>>& groups() const = 0;
  virtual bool has_deadline() const = 0;
  virtual bool DeadlinePassed() const = 0;
  virtual RandomStream& rng() = 0;
  // A draw or pass that found no informative pair before the budget was met.
  virtual void CountUnscorableDraw() = 0;
};

class OrderRule {
 public:
  virtual ~OrderRule() = default;
  virtual std::unique_ptr<OrderRule> Clone() const = 0;
  // Spends this viewpoint's budget; adds the pairs scored to *scored (the hybrid also fills the
  // estimate's group sizes, draws and moved draws).
  virtual void Score(ScoringContext& context, Estimate* out, std::uint64_t* scored) = 0;
  // Hypothesis h was created; feature `slot` arrived (or was queued again for a new map).
  virtual void HypothesisAdded(std::uint32_t /*h*/) {}
  virtual void FeatureArrived(std::uint32_t /*slot*/) {}
  // Every hypothesis and feature is forgotten (a new start, or a new global map: the features
  // then arrive again).
  virtual void Restart() {}
};

// The scenario's rule, and each rule by name (their files: src/order_*.cpp).
std::unique_ptr<OrderRule> MakeOrderRule(config::Relocator::Scheme scheme);
std::unique_ptr<OrderRule> MakeHybridRule();
std::unique_ptr<OrderRule> MakeDepthFirstRule();
std::unique_ptr<OrderRule> MakeBreadthFirstRule();
std::unique_ptr<OrderRule> MakeExhaustiveRule();

// A copyable owner of an order rule (copies clone it): IncrementalRansac stays copyable.
class OrderRuleHolder {
 public:
  OrderRuleHolder() = default;
  explicit OrderRuleHolder(std::unique_ptr<OrderRule> rule) : rule_(std::move(rule)) {}
  OrderRuleHolder(const OrderRuleHolder& other)
      : rule_(other.rule_ ? other.rule_->Clone() : nullptr) {}
  OrderRuleHolder& operator=(const OrderRuleHolder& other) {
    if (this != &other) rule_ = other.rule_ ? other.rule_->Clone() : nullptr;
    return *this;
  }
  OrderRuleHolder(OrderRuleHolder&&) noexcept = default;
  OrderRuleHolder& operator=(OrderRuleHolder&&) noexcept = default;
  OrderRule* operator->() const { return rule_.get(); }

 private:
  std::unique_ptr<OrderRule> rule_;
};

}  // namespace reloc::relocator
