// The local mapper's book of its landmarks (what it keeps of each besides the filter's
// estimate: records, merges, the known-closure labels) and what it publishes of them: which
// landmarks localize the robot, which are in the published map, the snapshot. The association
// itself is in local_mapper.cpp, its candidates in candidates.cpp. No DDS.
#include <algorithm>

#include "reloc/seif/local_mapper.h"

namespace reloc::seif {

LocalMap ToLocalMap(const LocalMapUpdate& update) {
  LocalMap map;
  map.stamp = update.stamp;
  map.robot_in_local = update.robot_in_local;
  map.features.reserve(update.features.size());
  for (const auto& f : update.features) {
    map.features.push_back(LocalMapFeature{f.id, f.position_m, f.first_seq});
  }
  map.observed_ids = update.observed_ids;
  return map;
}

void LocalMapper::AddLandmarkRecord(std::uint64_t seq, double t_s) {
  landmarks_.emplace_back(seq, t_s, odometry_variance_, travelled_m_);
}

int LocalMapper::KnownClosure(std::int64_t label, const std::vector<std::int32_t>& paired) const {
  if (label < 0) return -1;
  const auto known = landmark_of_label_.find(label);
  if (known == landmark_of_label_.end() || !landmarks_[known->second].alive) return -1;
  const bool taken = std::find(paired.begin(), paired.end(), known->second) != paired.end();
  return taken ? -1 : known->second;
}

void LocalMapper::Record(int k, const Eigen::Vector2d& point, double t_s) {
  LandmarkRecord& l = landmarks_[k];
  l.Observe(point, t_s, odometry_variance_, travelled_m_);
  // Each observed position carries (at least) the range noise in every direction.
  if (l.alive && l.Drifting(options_.drift_speed_mps(), options_.drift_chi2(), q_(0, 0))) {
    l.alive = false;
    ++stats_.drifting_landmarks;
  }
}

void LocalMapper::MergeUnresolved(const std::vector<int>& observed) {
  if (resolution_m_ <= 0.0) return;
  const std::vector<int> nearby = RecentAndActive();
  for (const int a : observed) {
    if (!landmarks_[a].alive) continue;
    for (const int b : nearby) {
      if (a == b || !landmarks_[b].alive) continue;
      if ((seif_.landmark(a) - seif_.landmark(b)).squaredNorm() >= resolution_m_ * resolution_m_) {
        continue;
      }
      // The one with fewer observations (then the younger) leaves the map.
      const bool a_leaves = landmarks_[a].observations < landmarks_[b].observations ||
                            (landmarks_[a].observations == landmarks_[b].observations && a > b);
      landmarks_[a_leaves ? a : b].alive = false;
      ++stats_.merged_landmarks;
      if (a_leaves) break;
    }
  }
}

bool LocalMapper::Localizes(int k) const {
  return options_.localize_confirm_s() <= 0.0 || rigidity_.Confirmed(k);
}

bool LocalMapper::Published(int k) const {
  const LandmarkRecord& l = landmarks_.at(static_cast<std::size_t>(k));
  if (options_.publish_travel_m() > 0.0 &&
      travelled_m_ - l.travelled_at_last_m > options_.publish_travel_m()) {
    return false;
  }
  return l.alive && l.span_s() >= options_.confirm_span_s();
}

LocalMapUpdate LocalMapper::Snapshot(const StampedSeq& stamp) const {
  LocalMapUpdate out;
  out.stamp = stamp;
  out.robot_in_local = seif_.robot();
  out.features.reserve(static_cast<std::size_t>(seif_.landmark_count()));
  for (int k = 0; k < seif_.landmark_count(); ++k) {
    if (!Published(k)) continue;
    out.features.push_back(
        MappedFeature{static_cast<std::uint32_t>(k), seif_.landmark(k), landmarks_[k].first_seq});
  }
  return out;
}

}  // namespace reloc::seif
