#include "reloc/common/local_map_delta.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

namespace reloc {
namespace {

// A mapper's maps: features appear, move (a few each viewpoint) and leave.
std::vector<LocalMap> MapSequence(std::size_t n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coord(-50.0, 50.0);
  std::vector<LocalMap> maps;
  LocalMap map;
  map.map_id = 7;
  std::uint32_t next_id = 0;
  for (std::size_t seq = 1; seq <= n; ++seq) {
    map.stamp.seq = seq;
    map.stamp.stamp_ns = static_cast<std::int64_t>(seq) * 1000;
    map.robot_in_local = Pose2(coord(rng), coord(rng), 0.1 * static_cast<double>(seq));
    for (int k = 0; k < 3; ++k) {
      map.features.push_back(LocalMapFeature{next_id++, {coord(rng), coord(rng)}, seq});
    }
    for (int k = 0; k < 4 && !map.features.empty(); ++k) {
      auto& f = map.features[rng() % map.features.size()];
      f.position_m += Eigen::Vector2d(1e-9 * coord(rng), 1e-9 * coord(rng));
    }
    if (seq % 3 == 0 && map.features.size() > 5) {
      map.features.erase(map.features.begin() + static_cast<long>(rng() % map.features.size()));
    }
    map.observed_ids = {map.features.back().id};
    maps.push_back(map);
  }
  return maps;
}

void ExpectIdentical(const LocalMap& a, const LocalMap& b) {
  EXPECT_EQ(a.stamp.seq, b.stamp.seq);
  EXPECT_EQ(a.stamp.stamp_ns, b.stamp.stamp_ns);
  EXPECT_EQ(a.map_id, b.map_id);
  const double pa[3] = {a.robot_in_local.x(), a.robot_in_local.y(), a.robot_in_local.theta()};
  const double pb[3] = {b.robot_in_local.x(), b.robot_in_local.y(), b.robot_in_local.theta()};
  EXPECT_EQ(std::memcmp(pa, pb, sizeof pa), 0);
  EXPECT_EQ(a.observed_ids, b.observed_ids);
  ASSERT_EQ(a.features.size(), b.features.size());
  for (std::size_t k = 0; k < a.features.size(); ++k) {
    EXPECT_EQ(a.features[k].id, b.features[k].id);
    EXPECT_EQ(a.features[k].first_seq, b.features[k].first_seq);
    EXPECT_EQ(
        std::memcmp(
            a.features[k].position_m.data(), b.features[k].position_m.data(), 2 * sizeof(double)),
        0);
  }
}

TEST(LocalMapDelta, TheDecodedMapsAreTheEncodedOnesBitForBitAndDeltasAreSmall) {
  LocalMapEncoder encoder(16);
  LocalMapDecoder decoder;
  std::size_t keyframes = 0, sent_features = 0;
  const auto maps = MapSequence(200, 1);
  for (const auto& whole : maps) {
    LocalMap sent, decoded;
    LocalMapDelta delta;
    encoder.Encode(whole, &sent, &delta);
    keyframes += delta.delta ? 0 : 1;
    sent_features += sent.features.size();
    const auto result = decoder.Apply(sent, delta, &decoded);
    ASSERT_TRUE(result == LocalMapDecoder::Result::kWhole ||
                result == LocalMapDecoder::Result::kApplied);
    ExpectIdentical(decoded, whole);
  }
  EXPECT_EQ(keyframes, 200u / 16 + 1);
  // The last map alone holds about 400 features; deltas carry about 7 each.
  EXPECT_LT(sent_features, 200u * 30);
}

TEST(LocalMapDelta, ADecoderGivenNoOutputStillHoldsTheNewestMap) {
  LocalMapEncoder encoder(16);
  LocalMapDecoder decoder;
  EXPECT_EQ(decoder.held(), nullptr);
  const auto maps = MapSequence(40, 3);
  for (const auto& whole : maps) {
    LocalMap sent;
    LocalMapDelta delta;
    encoder.Encode(whole, &sent, &delta);
    ASSERT_TRUE(LocalMapDecoder::Whole(decoder.Apply(sent, delta, nullptr)));
    ASSERT_NE(decoder.held(), nullptr);
    ExpectIdentical(*decoder.held(), whole);
  }
}

TEST(LocalMapDelta, ALateDecoderWaitsForTheNextKeyframe) {
  LocalMapEncoder encoder(8);
  LocalMapDecoder decoder;
  const auto maps = MapSequence(30, 2);
  std::vector<LocalMapDecoder::Result> results;
  for (std::size_t k = 0; k < maps.size(); ++k) {
    LocalMap sent, decoded;
    LocalMapDelta delta;
    encoder.Encode(maps[k], &sent, &delta);
    if (k < 3) continue;  // not there yet
    results.push_back(decoder.Apply(sent, delta, &decoded));
    if (results.back() != LocalMapDecoder::Result::kNoBase) ExpectIdentical(decoded, maps[k]);
  }
  // Keyframes at maps 1, 9, 17, 25 (k = 0, 8, ...): map 4 to 8 have no base.
  for (std::size_t k = 0; k < 5; ++k) EXPECT_EQ(results[k], LocalMapDecoder::Result::kNoBase);
  EXPECT_EQ(results[5], LocalMapDecoder::Result::kWhole);
  EXPECT_EQ(results[6], LocalMapDecoder::Result::kApplied);
}

TEST(LocalMapDelta, WithoutAPeriodAKeyframeGoesOutFirstAndWhenAsked) {
  LocalMapEncoder encoder(0);
  LocalMapDecoder late;
  const auto maps = MapSequence(60, 4);
  std::vector<std::size_t> keyframes;
  for (std::size_t k = 0; k < maps.size(); ++k) {
    LocalMap sent, decoded;
    LocalMapDelta delta;
    encoder.Encode(maps[k], &sent, &delta);
    if (!delta.delta) keyframes.push_back(k);
    if (k < 20) continue;  // the late consumer is not there yet
    const auto result = late.Apply(sent, delta, &decoded);
    // It asks when it cannot use what it gets; the next map is whole.
    if (result == LocalMapDecoder::Result::kNoBase) encoder.RequestKeyframe();
    if (LocalMapDecoder::Whole(result)) ExpectIdentical(decoded, maps[k]);
  }
  EXPECT_EQ(keyframes, (std::vector<std::size_t>{0, 21}));
  ASSERT_NE(late.held(), nullptr);
  ExpectIdentical(*late.held(), maps.back());
}

TEST(LocalMapDelta, ADeltaThatDoesNotFitIsRefusedUntilTheNextKeyframe) {
  LocalMapEncoder encoder(100);
  LocalMapDecoder decoder;
  const auto maps = MapSequence(20, 3);
  LocalMap sent, decoded;
  LocalMapDelta delta;
  for (std::size_t k = 0; k < 10; ++k) {
    encoder.Encode(maps[k], &sent, &delta);
    ASSERT_NE(decoder.Apply(sent, delta, &decoded), LocalMapDecoder::Result::kNoBase);
  }
  encoder.Encode(maps[10], &sent, &delta);
  ASSERT_TRUE(delta.delta);
  LocalMapDelta bad = delta;
  bad.removed_ids.push_back(999999);  // never in the map
  EXPECT_EQ(decoder.Apply(sent, bad, &decoded), LocalMapDecoder::Result::kInconsistent);
  EXPECT_EQ(decoder.Apply(sent, delta, &decoded), LocalMapDecoder::Result::kNoBase);
  encoder.Reset();
  encoder.Encode(maps[11], &sent, &delta);
  EXPECT_FALSE(delta.delta);  // after Reset: a keyframe
  ASSERT_EQ(decoder.Apply(sent, delta, &decoded), LocalMapDecoder::Result::kWhole);
  encoder.Encode(maps[12], &sent, &delta);
  ASSERT_TRUE(delta.delta);
  bad = delta;
  bad.feature_count += 1;
  EXPECT_EQ(decoder.Apply(sent, bad, &decoded), LocalMapDecoder::Result::kInconsistent);
}

TEST(LocalMapDelta, ANewMapOrAMapNotOrderedByIdIsSentWhole) {
  LocalMapEncoder encoder(100);
  auto maps = MapSequence(4, 4);
  LocalMap sent;
  LocalMapDelta delta;
  encoder.Encode(maps[0], &sent, &delta);
  encoder.Encode(maps[1], &sent, &delta);
  EXPECT_TRUE(delta.delta);
  maps[2].map_id = 8;  // the mapper started over
  encoder.Encode(maps[2], &sent, &delta);
  EXPECT_FALSE(delta.delta);
  maps[3].map_id = 8;
  std::swap(maps[3].features.front(), maps[3].features.back());
  encoder.Encode(maps[3], &sent, &delta);
  EXPECT_FALSE(delta.delta);
  EXPECT_EQ(sent.features.size(), maps[3].features.size());
  LocalMapEncoder whole_only(1);
  encoder = whole_only;
  for (const auto& m : maps) {
    encoder.Encode(m, &sent, &delta);
    EXPECT_FALSE(delta.delta);
  }
}

TEST(LocalMapDelta, AReplayedOlderKeyframeDoesNotReplaceTheMapHeld) {
  LocalMapEncoder encoder(4);
  LocalMapDecoder decoder;
  const auto maps = MapSequence(8, 5);
  std::vector<LocalMap> sent(maps.size());
  std::vector<LocalMapDelta> deltas(maps.size());
  LocalMap decoded;
  for (std::size_t k = 0; k < 6; ++k) {
    encoder.Encode(maps[k], &sent[k], &deltas[k]);
    decoder.Apply(sent[k], deltas[k], &decoded);
  }
  ASSERT_FALSE(deltas[0].delta);  // the first map goes whole
  EXPECT_EQ(decoder.Apply(sent[0], deltas[0], &decoded), LocalMapDecoder::Result::kWhole);
  encoder.Encode(maps[6], &sent[6], &deltas[6]);
  ASSERT_TRUE(deltas[6].delta);
  EXPECT_EQ(decoder.Apply(sent[6], deltas[6], &decoded), LocalMapDecoder::Result::kApplied);
  ExpectIdentical(decoded, maps[6]);
}

}  // namespace
}  // namespace reloc
