#pragma once
// The skeleton of a relocator stage (ransac-relocator, the example plain-ransac-relocator, yours):
// run_info, the latched global map in parts and the local map in; one estimate per local map out,
// keyed by the relocator's name; lockstep acknowledgements. It follows the newest run, puts the
// global map back together (MapAssembler: parts in any order, before or after their run_info;
// refused parts counted), sends ready (ack 0) once the local-map stream is matched and the map is
// in (or map_wait_s has passed: then the estimates say waiting-for-map until it comes), replays
// the run's local maps that came before its run_info, drops repeated and older local maps and
// counts gaps (per robot), acknowledges every viewpoint, refreshes the health file, logs progress
// and its statistics (a line per robot) and, with exit_when_done, returns once every robot's last
// viewpoint is done.
//
// A relocator supplies a RelocatorCore per robot of the run (made by a factory; every robot is
// relocated on its own, against the map they share): what a new run, a whole global map and one
// local map do.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "reloc/common/estimate.h"
#include "reloc/common/types.h"
#include "reloc/node/cli.h"

namespace reloc::dds {

class RelocatorCore {
 public:
  virtual ~RelocatorCore() = default;
  // A new run starts (its seed): forget the last one, map included.
  virtual void Reset(std::uint64_t seed) = 0;
  // The run's global map is whole. False, with the reason, when it cannot be used: the stage
  // counts it and waits for another.
  virtual bool SetGlobalMap(const GlobalMap& map, std::string* why) = 0;
  virtual bool has_map() const = 0;
  // One local map, newer than every one before: its estimate, or none to publish nothing.
  virtual std::optional<Estimate> Process(const LocalMap& local) = 0;
  // The core's part of the statistics line, e.g. "3 hypotheses from 4 triples".
  virtual std::string Stats() const = 0;
};

struct RelocatorStageOptions {
  CommonOptions common;
  std::string name;  // estimate key, participant and lockstep consumer name
  bool exit_when_done = false;
  double map_wait_s = 5.0;  // send ready without a global map after this long
  // Scaled out: this instance's name among the stage's (`name`'s) instances, which share the
  // run's robots (reloc/node/instance_group.h); empty: the only one, every robot its own.
  std::string instance;
  // Ready only once this many instances of the stage are live (so that the robots are shared
  // before the run starts).
  std::size_t members = 1;
};

// --map-wait-s, --exit-when-done, --instance, --members and the common options (each relocator
// adds its own --name).
void AddRelocatorStageOptions(CLI::App& app, RelocatorStageOptions& options);

// A fresh core for one robot of a new run (Reset with the run's seed follows).
using RelocatorCoreFactory = std::function<std::unique_ptr<RelocatorCore>(std::uint32_t robot)>;

// Runs the stage until shutdown (or the run's end with exit_when_done); the exit status.
int RunRelocatorStage(const RelocatorStageOptions& options, RelocatorCoreFactory make_core);

}  // namespace reloc::dds
