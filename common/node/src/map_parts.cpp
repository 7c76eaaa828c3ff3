#include "reloc/node/map_parts.h"

#include <fmt/format.h>

#include <algorithm>

#include "reloc/node/convert.h"
#include "reloc/node/sample_limits.h"

namespace reloc::dds {
namespace {

bool SameArea(const msg::Box2& a, const msg::Box2& b) {
  return a.min_x_m() == b.min_x_m() && a.min_y_m() == b.min_y_m() && a.max_x_m() == b.max_x_m() &&
         a.max_y_m() == b.max_y_m();
}

}  // namespace

std::vector<msg::GlobalMapPart> SplitMap(const GlobalMap& map, std::size_t landmarks_per_part) {
  const std::size_t per = std::max<std::size_t>(1, landmarks_per_part);
  const std::size_t n = map.landmarks.size();
  const std::size_t count = std::max<std::size_t>(1, (n + per - 1) / per);
  std::vector<msg::GlobalMapPart> parts(count);
  for (std::size_t k = 0; k < count; ++k) {
    msg::GlobalMapPart& part = parts[k];
    part.header(ToIdl(map.stamp));
    part.part(static_cast<std::uint32_t>(k));
    part.part_count(static_cast<std::uint32_t>(count));
    part.landmark_count(static_cast<std::uint32_t>(n));
    const std::size_t first = k * per;
    const std::size_t last = std::min(n, first + per);
    part.first_landmark(static_cast<std::uint32_t>(first));
    part.mapped_area().min_x_m(map.mapped_area.min_x_m);
    part.mapped_area().min_y_m(map.mapped_area.min_y_m);
    part.mapped_area().max_x_m(map.mapped_area.max_x_m);
    part.mapped_area().max_y_m(map.mapped_area.max_y_m);
    part.landmarks().resize(last - first);
    for (std::size_t i = first; i < last; ++i) {
      part.landmarks()[i - first].x_m(map.landmarks[i].x());
      part.landmarks()[i - first].y_m(map.landmarks[i].y());
    }
  }
  return parts;
}

std::string MapAssembler::Add(const msg::GlobalMapPart& part) {
  if (auto why = Oversized(part); !why.empty()) return Refuse(why);
  const std::uint32_t size = static_cast<std::uint32_t>(part.landmarks().size());
  if (part.part_count() == 0 || part.part() >= part.part_count()) {
    return Refuse(fmt::format("part {} of {}", part.part(), part.part_count()));
  }
  if (static_cast<std::uint64_t>(part.first_landmark()) + size > part.landmark_count()) {
    return Refuse(fmt::format("landmarks {} to {} of a map of {}",
                              part.first_landmark(),
                              static_cast<std::uint64_t>(part.first_landmark()) + size,
                              part.landmark_count()));
  }
  const std::uint32_t first = part.first_landmark();
  std::vector<Eigen::Vector2d> landmarks;
  landmarks.reserve(size);
  for (const auto& p : part.landmarks()) landmarks.emplace_back(p.x_m(), p.y_m());

  const std::uint64_t run = part.header().run_id();
  auto it = runs_.find(run);
  if (it != runs_.end()) {
    // A part that does not fit the parts held of its run is of a newer version of the map (a
    // source that published its map again): the newest wins, the older parts are dropped.
    const Partial& held = it->second;
    std::string conflict;
    if (part.part_count() != held.part_count || part.landmark_count() != held.landmark_count ||
        !SameArea(part.mapped_area(), held.mapped_area) ||
        part.header().stamp_ns() != held.header.stamp_ns()) {
      conflict = fmt::format(
          "{} parts, {} landmarks (or another area or stamp) where the held "
          "parts say {} parts, {} landmarks",
          part.part_count(),
          part.landmark_count(),
          held.part_count,
          held.landmark_count);
    } else if (const auto same = held.held.find(part.part()); same != held.held.end()) {
      if (same->second.first == first && same->second.second == landmarks) {
        ++repeats_;
        return {};
      }
      conflict = fmt::format("part {} again, with other landmarks", part.part());
    } else {
      for (const auto& [number, range] : held.held) {
        const std::uint64_t end = range.first + range.second.size();
        if (first < end && range.first < first + size) {
          conflict = fmt::format("part {} (landmarks {} to {}) overlaps part {} ({} to {})",
                                 part.part(),
                                 first,
                                 first + size,
                                 number,
                                 range.first,
                                 end);
          break;
        }
      }
    }
    if (!conflict.empty()) {
      ++restarts_;
      last_restart_ = conflict;
      runs_.erase(it);
      it = runs_.end();
    }
  }
  if (it == runs_.end()) {
    if (runs_.size() >= kRuns) {
      runs_.erase(std::min_element(runs_.begin(), runs_.end(), [](const auto& a, const auto& b) {
        return a.second.arrival < b.second.arrival;
      }));
    }
    Partial fresh;
    fresh.header = part.header();
    fresh.part_count = part.part_count();
    fresh.landmark_count = part.landmark_count();
    fresh.mapped_area = part.mapped_area();
    it = runs_.emplace(run, std::move(fresh)).first;
  }
  Partial& map = it->second;
  map.arrival = ++arrivals_;
  map.landmarks_held += size;
  map.held.emplace(part.part(), std::make_pair(first, std::move(landmarks)));
  if (map.held.size() == map.part_count && map.landmarks_held != map.landmark_count) {
    const std::string why =
        fmt::format("the run's {} parts hold {} of its {} landmarks: its map is dropped",
                    map.part_count,
                    map.landmarks_held,
                    map.landmark_count);
    runs_.erase(it);
    return Refuse(why);
  }
  return {};
}

std::optional<GlobalMap> MapAssembler::TakeWhole(std::uint64_t run_id) {
  const auto it = runs_.find(run_id);
  if (it == runs_.end() || it->second.held.size() < it->second.part_count) return std::nullopt;
  const Partial& p = it->second;
  GlobalMap map;
  map.stamp = FromIdl(p.header);
  map.mapped_area = Box2{p.mapped_area.min_x_m(),
                         p.mapped_area.min_y_m(),
                         p.mapped_area.max_x_m(),
                         p.mapped_area.max_y_m()};
  // Disjoint parts that add up to landmark_count (checked in Add) cover it exactly.
  map.landmarks.resize(p.landmark_count);
  for (const auto& [number, range] : p.held) {
    std::copy(range.second.begin(), range.second.end(), map.landmarks.begin() + range.first);
  }
  runs_.erase(it);
  return map;
}

std::uint32_t MapAssembler::parts_held(std::uint64_t run_id) const {
  const auto it = runs_.find(run_id);
  return it == runs_.end() ? 0 : static_cast<std::uint32_t>(it->second.held.size());
}

std::uint32_t MapAssembler::part_count(std::uint64_t run_id) const {
  const auto it = runs_.find(run_id);
  return it == runs_.end() ? 0 : it->second.part_count;
}

}  // namespace reloc::dds
