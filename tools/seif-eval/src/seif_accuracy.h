#pragma once
// seif-eval's measurement: one run of the sensor source, detector and SEIF local mapper in
// process, the map and the robot scored against ground truth. Evaluation only.

#include <cstdint>
#include <cstdio>

#include "reloc/common/types.h"
#include "reloc/pipeline/pipeline.h"
#include "scenario.pb.h"

namespace reloc::eval {

struct SeifAccuracy {
  // Returns SEIF placed on a landmark (creating it or updating it); wrong: from another true
  // landmark than the map landmark's owner (the one most of its returns came from).
  std::uint64_t associations = 0, wrong_associations = 0, landmarks = 0, spurious_landmarks = 0;
  // Wrong at the sensor's resolution: the return's landmark and the map landmark's owner are in
  // different clusters (true landmarks chained closer than 2 range sigmas).
  std::uint64_t wrong_cluster_associations = 0;
  // Map landmarks owned by a true landmark that owns another one already.
  std::uint64_t duplicate_landmarks = 0;
  double landmark_rms_m = 0.0, dead_reckoning_landmark_rms_m = 0.0;
  double goal_error_m = 0.0, dead_reckoning_goal_error_m = 0.0, goal_heading_error_rad = 0.0;
  // After the best rigid alignment of the mapped landmarks onto their true positions: the map's
  // shape error, and the robot's error against its own map (what relocation can at best reach).
  double shape_rms_m = -1.0, aligned_goal_error_m = -1.0;
  double goal_error_along_m = 0.0, goal_error_lateral_m = 0.0;  // start frame: x ahead, y left
  Pose2 robot_in_local;
  // The batch least-squares reference on the same data and association (with --batch).
  double batch_landmark_rms_m = -1.0, batch_goal_error_m = -1.0;
  // The same with the true association (every static-landmark return of the features): the
  // information the measurements hold, whatever the association.
  double true_batch_landmark_rms_m = -1.0,
         true_batch_goal_error_m = -1.0;  // the mapper's final estimate
  // What the relocator is given: over the viewpoints with a published local map, the mean share
  // of its features owned by a moving object, and by a true landmark that owns a published
  // feature with more returns already (a copy); and the median over those viewpoints of the
  // shape error of the rest (rms after their best rigid alignment onto the true positions). The
  // owners are judged by the returns up to each viewpoint.
  double published_mover_share = 0.0, published_copy_share = 0.0, published_shape_m = -1.0;
  double median_us = 0.0, max_us = 0.0;
  std::size_t map_size = 0;
};

// `until_s` > 0: the run stops at the first viewpoint that far after the start, and the map is
// judged there (what the relocator has to work with by then). `trace`: one CSV line per feature
// return (what SEIF made of it beside the truth), or null.
SeifAccuracy MeasureSeif(const config::Scenario& scenario,
                         bool batch,
                         const pipeline::Oracles& oracles,
                         double until_s,
                         std::FILE* trace);

}  // namespace reloc::eval
