#pragma once
// The work of taifun-map (the tool's main only declares options): its four
// subcommands over the points of a map (docs/maps.md, study/map.hpp):
//   Plan    the points' keys and values on stdout, one line each
//   Point   compute one point (by key) into its point file
//   Gather  the point files into the map (every point must be there and match the case)
//   Run     compute the missing or stale points, then gather
#include <string>
#include <vector>

#include "core/log.hpp"
#include "input/load_case.hpp"
#include "study/map.hpp"

namespace taifun::study {

enum class MapCommand { Plan, Point, Gather, Run };

struct MapRequest {
  MapCommand command = MapCommand::Plan;
  std::string case_file;
  std::vector<std::string> axes;  // --axis
  input::LoadOptions load;        // --set, --lenient, --strict
  std::string key;                // Point: --key
  std::string output;             // Point: the point file; Gather, Run: the map file
  std::string points_dir;         // Gather, Run: --points (Run: empty = <map stem>.points)
  int threads = 0;                // Run: -j
  PointOptions point;             // Point, Run: --no-lyapunov, --lyapunov-interval
  bool progress = true;           // a progress bar on a terminal (Run)
  int argc = 0;                   // the command line, for the provenance
  const char* const* argv = nullptr;
};

// Runs the subcommand; returns kExitOk, errors are thrown (an interruption of Run keeps the
// finished point files).
int run_map(const MapRequest& request, Log& log);

}  // namespace taifun::study
