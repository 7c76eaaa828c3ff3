// The decision (decision.cpp) on a map with a symmetry: the held answer (hold_answer) against
// the preference rule's order on ties. Pure core code: no DDS, no network.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "reloc/relocator/incremental_ransac.h"
#include "relocator_test_support.h"

namespace reloc::relocator {
namespace {

// A square of landmarks (a 90-degree symmetry about the origin) and markers that tell its four
// transforms apart. A is the identity; B the rotation by 90 degrees. The local map (in A's frame)
// holds the square, a feature exactly on marker LA under A, and three features that B maps 0.2 m
// from its markers LB1-3: inliers at the 0.3 m inlier radius (B has the best ratio and ranks
// first), not at the 0.1 m final radius (the finalists' count: A 5, B 4).
struct SymmetricProblem {
  GlobalMap map;
  std::vector<LocalMapFeature> square, mark_a, mark_b, exact_b;
};

Eigen::Vector2d Rot90Inverse(const Eigen::Vector2d& p) { return {p.y(), -p.x()}; }

SymmetricProblem MakeSymmetricProblem() {
  SymmetricProblem p;
  p.map.mapped_area = Box2{-10.0, -10.0, 10.0, 10.0};
  const std::vector<Eigen::Vector2d> corners = {{2, 2}, {-2, 2}, {-2, -2}, {2, -2}};
  const Eigen::Vector2d la(5, 1), lb4(-6, -1);
  const std::vector<Eigen::Vector2d> lb = {{-4, 3}, {-3, -5}, {4, -4}};
  const std::vector<Eigen::Vector2d> off = {{0.2, 0}, {0, 0.2}, {-0.2, 0}};
  p.map.landmarks = corners;
  p.map.landmarks.push_back(la);
  p.map.landmarks.insert(p.map.landmarks.end(), lb.begin(), lb.end());
  p.map.landmarks.push_back(lb4);
  std::uint32_t id = 1;
  const auto feature = [&](const Eigen::Vector2d& at) {
    LocalMapFeature f;
    f.id = id++;
    f.position_m = at;
    f.first_seq = 1;
    return f;
  };
  for (const auto& c : corners) p.square.push_back(feature(c));
  p.mark_a.push_back(feature(la));
  for (std::size_t i = 0; i < lb.size(); ++i)
    p.mark_b.push_back(feature(Rot90Inverse(lb[i] + off[i])));
  p.exact_b.push_back(feature(Rot90Inverse(lb4)));
  return p;
}

LocalMap Viewpoint(std::uint64_t seq, const std::vector<std::vector<LocalMapFeature>>& parts) {
  LocalMap local;
  local.stamp.seq = seq;
  local.robot_in_local = Pose2(0.0, -6.0, 0.0);  // away from the symmetry's centre
  for (const auto& part : parts) {
    for (const auto& f : part) {
      local.features.push_back(f);
      local.observed_ids.push_back(f.id);
    }
  }
  return local;
}

// Where psi puts the robot, against where transform `truth` puts it.
double Offset(const Estimate& e, const Pose2& truth) {
  const Pose2 robot(0.0, -6.0, 0.0);
  return ((e.global_from_local * robot).translation() - (truth * robot).translation()).norm();
}

struct Phases {
  Estimate first, tie, beaten;  // the last estimate of each phase
  bool held_on_tie = false;
};

Phases RunPhases(bool hold) {
  const SymmetricProblem p = MakeSymmetricProblem();
  config::Relocator options = Options(config::Relocator::HYBRID);
  options.set_triples_per_feature(64);  // every triangle of the eight features
  options.set_final_candidates(16);
  options.set_final_radius_m(0.1);
  options.set_hold_answer(hold);
  IncrementalRansac relocator(options, 1);
  std::string why;
  EXPECT_TRUE(relocator.SetGlobalMap(p.map, &why)) << why;
  Phases out;
  std::uint64_t seq = 0;
  for (int v = 0; v < 4; ++v) {  // everything seen
    out.first = relocator.Process(Viewpoint(++seq, {p.square, p.mark_a, p.mark_b})).value();
  }
  for (int v = 0; v < 4; ++v) {  // A's marker gone: the four transforms match four features each
    out.tie = relocator.Process(Viewpoint(++seq, {p.square, p.mark_b})).value();
    out.held_on_tie = out.held_on_tie || out.tie.answer_held;
  }
  for (int v = 0; v < 4; ++v) {  // a feature exactly on B's fourth marker: B matches five
    out.beaten = relocator.Process(Viewpoint(++seq, {p.square, p.mark_b, p.exact_b})).value();
  }
  return out;
}

TEST(IncrementalRansacDecision, AHeldAnswerStaysOnATieAndGivesWayWhenBeaten) {
  const Pose2 a(0.0, 0.0, 0.0);
  const Pose2 b(0.0, 0.0, M_PI / 2);
  const Phases plain = RunPhases(false);
  const Phases held = RunPhases(true);
  // Everything seen: A matches five features at the final radius, B four; both choose A.
  for (const Phases* run : {&plain, &held}) {
    EXPECT_LT(Offset(run->first, a), 0.1);
    EXPECT_EQ(run->first.final_inliers, 5u);
    EXPECT_FALSE(run->first.answer_held);
  }
  // The tie: without the hold the preference rule's order decides, and B ranks first; with it
  // the answer stays A, matching as many.
  EXPECT_LT(Offset(plain.tie, b), 0.1);
  EXPECT_FALSE(plain.held_on_tie);
  EXPECT_LT(Offset(held.tie, a), 0.1);
  EXPECT_EQ(held.tie.final_inliers, 4u);
  EXPECT_TRUE(held.held_on_tie);
  // B matches one more than the held A: the answer gives way.
  for (const Phases* run : {&plain, &held}) {
    EXPECT_LT(Offset(run->beaten, b), 0.1);
    EXPECT_FALSE(run->beaten.answer_held);
  }
}

}  // namespace
}  // namespace reloc::relocator
