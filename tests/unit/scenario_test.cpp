#include "reloc/common/scenario.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "reloc/testing/test_support.h"

namespace reloc {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// The problems ValidateScenario finds in the paper's scenario after `edit`.
std::string ProblemsAfter(const std::function<void(config::Scenario&)>& edit) {
  config::Scenario s = testing::PaperScenario();
  edit(s);
  std::string all;
  for (const auto& p : ValidateScenario(s)) all += p + "\n";
  return all;
}

TEST(Scenario, ThePaperScenarioIsValidAndIsThePapersSetup) {
  const config::Scenario s = testing::PaperScenario();
  EXPECT_TRUE(ValidateScenario(s).empty());
  EXPECT_EQ(s.world().landmark_count(), 20000u);
  EXPECT_DOUBLE_EQ(s.world().bounds().min_x_m(), -400);
  EXPECT_DOUBLE_EQ(s.world().bounds().max_y_m(), 100);
  EXPECT_DOUBLE_EQ(s.mapped_area().min_y_m(), -20);
  EXPECT_DOUBLE_EQ(s.mapped_area().max_y_m(), 20);
  EXPECT_DOUBLE_EQ(s.change().ratio(), 0.5);
  EXPECT_DOUBLE_EQ(s.laser().max_range_m(), 10);
  EXPECT_DOUBLE_EQ(s.laser().range_sigma_m(), 0.01);
  EXPECT_DOUBLE_EQ(s.laser().bearing_sigma_deg(), 0.5);
  EXPECT_DOUBLE_EQ(s.odometry().translation_sigma_ratio(), 0.01);
  EXPECT_EQ(ViewpointCount(s.path()), 400u);
}

TEST(Scenario, EveryShippedScenarioLoadsAndIsValid) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(testing::SourcePath("scenarios"))) {
    if (entry.path().extension() != ".textproto") continue;
    SCOPED_TRACE(entry.path().string());
    const config::Scenario s = LoadScenario(entry.path().string());
    EXPECT_THAT(ValidateScenario(s), ::testing::IsEmpty());
    ++count;
  }
  EXPECT_GE(count, 2);
}

// paper-loose is the default scenario but for the relocator's generation and scoring.
TEST(Scenario, ThePaperRegimeDiffersFromTheDefaultOnlyInTheRelocator) {
  config::Scenario loose = LoadScenario(testing::SourcePath("scenarios/paper-loose.textproto"));
  config::Scenario paper = testing::PaperScenario();
  EXPECT_TRUE(loose.relocator().literal_scoring());
  EXPECT_GT(loose.relocator().triangle_tolerance_m(), paper.relocator().triangle_tolerance_m());
  loose.clear_relocator();
  paper.clear_relocator();
  loose.clear_name();
  paper.clear_name();
  EXPECT_EQ(loose.SerializeAsString(), paper.SerializeAsString());
}

// The scaling scenarios are the default scenario in a longer world at the same densities.
TEST(Scenario, TheLargerWorldsDifferFromTheDefaultOnlyInLengthAtTheSameDensity) {
  const config::Scenario paper = testing::PaperScenario();
  const auto area = [](const config::Box& b) {
    return (b.max_x_m() - b.min_x_m()) * (b.max_y_m() - b.min_y_m());
  };
  for (const char* name : {"paper-10x", "paper-100x", "paper-2m"}) {
    SCOPED_TRACE(name);
    config::Scenario big =
        LoadScenario(testing::SourcePath(std::string("scenarios/") + name + ".textproto"));
    const double scale = area(big.world().bounds()) / area(paper.world().bounds());
    EXPECT_GE(scale, 10.0);
    EXPECT_DOUBLE_EQ(big.world().landmark_count(), scale * paper.world().landmark_count());
    EXPECT_DOUBLE_EQ(big.moving_objects().count(), scale * paper.moving_objects().count());
    EXPECT_DOUBLE_EQ(area(big.mapped_area()), scale * area(paper.mapped_area()));
    EXPECT_EQ(big.mapped_area().min_y_m(), paper.mapped_area().min_y_m());
    EXPECT_EQ(big.mapped_area().max_y_m(), paper.mapped_area().max_y_m());
    config::Scenario base = paper;
    for (config::Scenario* s : {&big, &base}) {
      s->clear_name();
      s->mutable_world()->clear_bounds();
      s->mutable_world()->clear_landmark_count();
      s->clear_mapped_area();
      s->mutable_moving_objects()->clear_count();
    }
    EXPECT_EQ(big.SerializeAsString(), base.SerializeAsString());
  }
}

TEST(Scenario, AMalformedFileFailsWithFileLineAndColumn) {
  const std::string text = "name: \"x\"\nworld {\n  landmark_count: -3\n}\n";
  EXPECT_THAT(ErrorOf([&] { ParseScenarioText(text, "bad.textproto"); }),
              HasSubstr("bad.textproto:3:19"));
}

TEST(Scenario, AMisspelledKeyIsAnErrorNotADefault) {
  const std::string text = "name: \"x\"\nchange { ration: 0.3 }\n";
  const std::string error = ErrorOf([&] { ParseScenarioText(text, "typo.textproto"); });
  EXPECT_THAT(error, HasSubstr("typo.textproto:2:"));
  EXPECT_THAT(error, HasSubstr("ration"));
}

TEST(Scenario, AMissingFileNamesThePath) {
  EXPECT_THAT(ErrorOf([] { LoadScenario("/nonexistent/x.textproto"); }),
              HasSubstr("/nonexistent/x.textproto: cannot open"));
}

TEST(Scenario, ARatioOutsideTheHalfOpenUnitIntervalNamesFieldAndRange) {
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_change()->set_ratio(1.0); }),
              HasSubstr("change.ratio: is 1, allowed [0, 1)"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_change()->set_ratio(-0.1); }),
              HasSubstr("change.ratio"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_change()->set_ratio(NAN); }),
              HasSubstr("change.ratio"));
}

TEST(Scenario, AMappedAreaOutsideTheWorldIsRejected) {
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_mapped_area()->set_max_x_m(500); }),
              HasSubstr("mapped_area: must lie inside world.bounds"));
}

TEST(Scenario, ZeroLandmarksAreRejected) {
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_world()->set_landmark_count(0); }),
              HasSubstr("world.landmark_count: is 0, allowed [1, 10000000]"));
}

TEST(Scenario, NegativeNoiseIsRejected) {
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_laser()->set_range_sigma_m(-0.01); }),
              HasSubstr("laser.range_sigma_m: is -0.01, allowed [0, inf)"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_odometry()->set_translation_sigma_ratio(-1); }),
              HasSubstr("odometry.translation_sigma_ratio"));
}

TEST(Scenario, TheFieldOfViewAndTheDetectionProbabilitiesAreBounded) {
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_laser()->set_field_of_view_deg(0); }),
              HasSubstr("laser.field_of_view_deg: must be in (0, 360]"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_laser()->set_field_of_view_deg(361); }),
              HasSubstr("laser.field_of_view_deg"));
  EXPECT_THAT(ProblemsAfter([](auto& s) {
                s.mutable_laser()->add_detection_probability(0.5);
                s.mutable_laser()->add_detection_probability(1.5);
              }),
              HasSubstr("laser.detection_probability: is 1.5, allowed [0, 1]"));
  EXPECT_THAT(
      ProblemsAfter([](auto& s) { s.mutable_laser()->add_detection_probability(std::nan("")); }),
      HasSubstr("laser.detection_probability"));
  EXPECT_EQ(ProblemsAfter([](auto& s) {
              s.mutable_laser()->set_field_of_view_deg(68);
              s.mutable_laser()->add_detection_probability(0.5);
              s.mutable_laser()->add_detection_probability(0.0);
            }),
            "");
}

TEST(Scenario, AnInvertedBoxAndAPathOutsideTheWorldAreRejected) {
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_world()->mutable_bounds()->set_min_y_m(200); }),
              HasSubstr("world.bounds: min_y_m must be less than max_y_m"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_path()->mutable_goal()->set_y_m(150); }),
              HasSubstr("path.goal: must lie inside world.bounds"));
}

TEST(Scenario, MissingRequiredSectionsAreNamed) {
  const config::Scenario s = ParseScenarioText("name: \"empty\"\n", "empty");
  std::string all;
  for (const auto& p : ValidateScenario(s)) all += p + "\n";
  EXPECT_THAT(all, HasSubstr("world.bounds: required"));
  EXPECT_THAT(all, HasSubstr("mapped_area: required"));
  EXPECT_THAT(all, HasSubstr("path.start: required"));
}

TEST(Scenario, TheTimeBetweenViewpointsAndObjectSpeedsAreBounded) {
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_path()->set_speed_mps(0.01); }),
              HasSubstr("path.step_m / path.speed_mps: is 50, allowed [0.001, 10] s"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_moving_objects()->set_max_speed_mps(1e12); }),
              HasSubstr("moving_objects.max_speed_mps"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_detector()->set_position_floor_sigma_m(0.0); }),
              HasSubstr("detector.position_floor_sigma_m: is 0, allowed (0, inf)"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_detector()->set_confirm_span_s(-1.0); }),
              HasSubstr("detector.confirm_span_s: is -1, allowed [0, 3600]"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_detector()->set_track_lifetime_s(NAN); }),
              HasSubstr("detector.track_lifetime_s"));
}

TEST(Scenario, TheLockstepWindowIsOneToThirtyTwoViewpoints) {
  for (const std::uint32_t w : {0u, 33u}) {
    EXPECT_THAT(ProblemsAfter([w](auto& s) { s.mutable_timing()->set_lockstep_window(w); }),
                HasSubstr("timing.lockstep_window: is " + std::to_string(w)));
  }
  for (const std::uint32_t w : {1u, 4u, 32u}) {
    EXPECT_EQ(ProblemsAfter([w](auto& s) { s.mutable_timing()->set_lockstep_window(w); }), "");
  }
}

TEST(Scenario, TheSeifAndRelocatorSectionsAreValidated) {
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_seif()->set_lost_step_rotation_sigma_rad(0); }),
              HasSubstr("seif.lost_step_rotation_sigma_rad: is 0, allowed (0, inf)"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_seif()->set_joint_probability(1.0); }),
              HasSubstr("seif.joint_probability: must be in (0, 1)"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_seif()->set_joint_node_budget(0); }),
              HasSubstr("seif.joint_node_budget"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_seif()->set_drift_speed_mps(-0.1); }),
              HasSubstr("seif.drift_speed_mps: is -0.1, allowed [0, inf)"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_seif()->set_confirm_span_s(NAN); }),
              HasSubstr("seif.confirm_span_s"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_seif()->set_publish_travel_m(-2); }),
              HasSubstr("seif.publish_travel_m: is -2, allowed [0, inf)"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_seif()->set_localize_confirm_s(-1); }),
              HasSubstr("seif.localize_confirm_s: is -1, allowed [0, inf)"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_seif()->set_rigidity_speed_mps(NAN); }),
              HasSubstr("seif.rigidity_speed_mps"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_seif()->set_rigidity_z(0); }),
              HasSubstr("seif.rigidity_z"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_seif()->set_rigidity_gap_s(-3); }),
              HasSubstr("seif.rigidity_gap_s"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_seif()->set_drift_chi2(0); }),
              HasSubstr("seif.drift_chi2: is 0, allowed (0, inf)"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_relocator()->set_pairs_per_viewpoint(0); }),
              HasSubstr("relocator.pairs_per_viewpoint: is 0, allowed [1, 1e8]"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_relocator()->set_follow_tolerance_m(-0.01); }),
              HasSubstr("relocator.follow_tolerance_m: is -0.01, allowed [0, inf)"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_relocator()->set_regenerate_moved_m(-1); }),
              HasSubstr("relocator.regenerate_moved_m: is -1, allowed [0, inf)"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_relocator()->set_verify_features(17); }),
              HasSubstr("relocator.verify_features: is 17, allowed [0, 16]"));
  EXPECT_THAT(
      ProblemsAfter([](auto& s) {
        s.mutable_relocator()->set_verify_features(4);
        s.mutable_relocator()->set_verify_min_inliers(5);
      }),
      HasSubstr("relocator.verify_min_inliers: is 5, allowed [1, relocator.verify_features]"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_relocator()->set_final_candidates(1001); }),
              HasSubstr("relocator.final_candidates: is 1001, allowed [0, 1000]"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_relocator()->set_final_radius_m(0.5); }),
              HasSubstr("relocator.final_radius_m: must not exceed relocator.inlier_radius_m"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_relocator()->set_hold_answer(true); }),
              HasSubstr("relocator.hold_answer: needs relocator.final_candidates > 1"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_relocator()->set_inlier_radius_m(NAN); }),
              HasSubstr("relocator.inlier_radius_m"));
  EXPECT_THAT(
      ProblemsAfter([](auto& s) { s.mutable_relocator()->set_max_triangle_side_m(1.0); }),
      HasSubstr("relocator.max_triangle_side_m: must exceed relocator.min_triangle_side_m"));
  EXPECT_THAT(ProblemsAfter([](auto& s) { s.mutable_relocator()->set_preference_groups(0); }),
              HasSubstr("relocator.preference_groups"));
  EXPECT_THAT(
      ProblemsAfter([](auto& s) { s.mutable_relocator()->set_relocated_max_false_alarms(-1); }),
      HasSubstr("relocator.relocated_max_false_alarms"));
  EXPECT_EQ(ProblemsAfter([](auto&) {}), "");
}

TEST(Scenario, CheckScenarioListsEveryProblem) {
  config::Scenario s = testing::PaperScenario();
  s.mutable_change()->set_ratio(2);
  s.mutable_laser()->set_max_range_m(0);
  const std::string error = ErrorOf([&] { CheckScenario(s, "edited"); });
  EXPECT_THAT(error, HasSubstr("edited: invalid scenario"));
  EXPECT_THAT(error, HasSubstr("change.ratio"));
  EXPECT_THAT(error, HasSubstr("laser.max_range_m"));
}

TEST(Scenario, PathLengthFollowsTheWaypoints) {
  config::Path path;
  path.mutable_start()->set_x_m(0);
  path.mutable_start()->set_y_m(0);
  auto* w = path.add_waypoints();
  w->set_x_m(3);
  w->set_y_m(4);
  path.mutable_goal()->set_x_m(3);
  path.mutable_goal()->set_y_m(10);
  path.set_step_m(0.5);
  EXPECT_DOUBLE_EQ(PathLength(path), 11.0);
  EXPECT_EQ(ViewpointCount(path), 22u);
}

// --set FIELD=VALUE: what every tool that reads a scenario takes after it.
TEST(ScenarioSettings, AFieldPathSetsScalarsEnumsStringsMessagesAndRepeatedFields) {
  config::Scenario s = testing::PaperScenario();
  ApplySettings(&s,
                {"relocator.index=TRIANGLE_HASH",
                 "relocator.triples_per_feature=64",
                 "change.ratio=0.35",
                 "seed=12",
                 "name=renamed",
                 "relocator.refine=false",
                 "path.start={x_m: 1.5 y_m: -10}",
                 "timing.lockstep_consumers=seif,hybrid"});
  EXPECT_EQ(s.relocator().index(), config::Relocator::TRIANGLE_HASH);
  EXPECT_EQ(s.relocator().triples_per_feature(), 64u);
  EXPECT_EQ(s.change().ratio(), 0.35);
  EXPECT_EQ(s.seed(), 12u);
  EXPECT_EQ(s.name(), "renamed");
  EXPECT_FALSE(s.relocator().refine());
  EXPECT_EQ(s.path().start().x_m(), 1.5);
  EXPECT_EQ(s.path().start().y_m(), -10.0);
  EXPECT_EQ(s.path().goal().y_m(), testing::PaperScenario().path().goal().y_m());  // untouched
  ASSERT_EQ(s.timing().lockstep_consumers_size(), 2);
  EXPECT_EQ(s.timing().lockstep_consumers(1), "hybrid");
  // A repeated field is replaced, not appended to; a later setting wins.
  ApplySettings(&s, {"timing.lockstep_consumers=evaluator", "seed=13", "name=\"quoted\""});
  ASSERT_EQ(s.timing().lockstep_consumers_size(), 1);
  EXPECT_EQ(s.seed(), 13u);
  EXPECT_EQ(s.name(), "quoted");
  EXPECT_NO_THROW(CheckScenario(s, "settings"));
}

TEST(ScenarioSettings, ABadSettingIsAClearErrorNamingIt) {
  config::Scenario s = testing::PaperScenario();
  const auto error = [&](const std::string& setting) {
    return ErrorOf([&] { ApplySetting(&s, setting); });
  };
  EXPECT_THAT(error("relocator.index"), HasSubstr("want FIELD=VALUE"));
  EXPECT_THAT(error("relocator.indx=TRIANGLE_HASH"),
              AllOf(HasSubstr("--set 'relocator.indx=TRIANGLE_HASH'"),
                    HasSubstr("Relocator has no field 'indx'"),
                    HasSubstr("triples_per_feature")));
  EXPECT_THAT(error("seed.x=1"), HasSubstr("'seed' is a value, not a section"));
  EXPECT_THAT(error("relocator.triples_per_feature=many"),
              HasSubstr("not a value of Relocator.triples_per_feature"));
  EXPECT_THAT(error("relocator.index=SOMETHING"), HasSubstr("not a value of Relocator.index"));
  // Nothing of a refused setting is applied (not even its section: a dataset section would make
  // the scenario a dataset's); a value out of range is CheckScenario's to refuse.
  EXPECT_EQ(s.relocator().index(), config::Relocator::PAIR_BANDS);
  EXPECT_THAT(error("dataset.robot=two"), HasSubstr("not a value of Dataset.robot"));
  EXPECT_FALSE(s.has_dataset());
  ApplySetting(&s, "change.ratio=1.5");
  EXPECT_THAT(ErrorOf([&] { CheckScenario(s, "x"); }), HasSubstr("change.ratio"));
}

}  // namespace
}  // namespace reloc
