#pragma once
// Post-flutter maps (taifun-map, docs/maps.md): a case run at every point of a grid
// of input values (study/grid.hpp), each point's motion after the transient classified
// (analysis/motion.hpp) and its largest Lyapunov exponent estimated (analysis/lyapunov.hpp).
//
// A point is identified by its KEY: the 64-bit FNV-1a hash (16 hex digits) of the point's
// canonical case text (case_text(): every value that differs from its default, in registry
// order, after the file, the --set lines and the point's axis lines were applied; output-only
// settings left out) and of kMapResultVersion. So a changed case gives new keys, while the
// points an extended axis shares with the old grid keep theirs. A point file stores the case
// text it was computed from; gather and run compare it (a hash collision or a stale file is
// never taken for the point).
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "analysis/motion.hpp"
#include "core/limits.hpp"
#include "core/log.hpp"
#include "input/load_case.hpp"
#include "io/admittance_cache.hpp"
#include "io/map_file.hpp"
#include "study/grid.hpp"

namespace taifun::study {

// The result of one point, the result version, the motion and status codes: what a point file
// and the map file store (io/map_file.hpp), the map's own vocabulary here.
using io::kMapResultVersion;
using io::kMotionMeanings;
using io::kStatusMeanings;
using io::motion_code;
using io::motion_from_code;
using io::PointResult;
using io::status_code;

// What the map is made of: the case file, its --set lines and the axes.
struct MapSpec {
  std::string case_file;
  std::string raw;          // the case file's text
  std::vector<Axis> axes;   // parse_axes
  input::LoadOptions load;  // the tool's input policy and its --set lines (load.sets)
  ResourceLimits limits;    // every point is refused above them (load_point)
};

// One point of the grid: its case, ready to run.
struct MapPoint {
  std::size_t index = 0;               // row-major flat index
  std::vector<double> values;          // the axis values
  std::vector<std::string> set_lines;  // the axis lines "Identifier = text"
  std::string label;                   // "Id=value;Id=value" (plan output)
  std::string case_text;               // canonical effective case (see above)
  std::string key;                     // 16 hex digits
  input::LoadedCase loaded;            // Delta tau = 'auto' resolved (loaded.config)
  std::string step_note;               // Delta tau = 'auto': the chosen step, for the log
};

// The canonical text of a loaded case: "Identifier = value" lines of every value that differs
// from its default (registry order), without the output-only settings (Output folder/to
// shell/to file, the Plot switches other than Plot points, the surface settings).
std::string case_text(const input::ParameterSet& parameters);
// The key of a case text: FNV-1a 64 of "taifun-map result v<kMapResultVersion>\n" + text.
std::string point_key(const std::string& case_text);

// Loads the case of point `flat` (file, sets, axis lines; every input rule applies). A bad value
// or an unrunnable point is Error(Input) naming the point ("point 3 (Lambda=-5): ..."). Studies
// (Iteration status, Automatic adjustment) are refused, and so are a point whose analysis window
// is empty (Skip until tau >= Max tau: no motion to classify) and a point above spec.limits
// (check_point_resources), so that `plan` (and the workflow at parse time) stops on them.
MapPoint load_point(const MapSpec& spec, std::size_t flat, Log& log);
// Every point (grid order), each checked as above.
std::vector<MapPoint> plan(const MapSpec& spec, Log& log);

// The resource rule of one point (core/limits.hpp): taifun-run's estimate of the case without
// its history (a point writes none) and with Max tau as the end (a map never extends a run),
// plus the window's recorded signal (tau and w of every step from Skip until tau to Max tau).
// Error(Input) naming the identifier, the estimate and the limit.
void check_point_resources(const input::LoadedCase& loaded, const ResourceLimits& limits);

struct PointOptions {
  bool lyapunov = true;            // estimate the exponent (doubles the cost of the window)
  double lyapunov_interval = 0.5;  // T of Benettin's method (tau); a whole number of steps
  double divergence_bound = 100.;  // |w/h| that declares divergence (taifun-run's default)
  io::CacheOptions cache;          // potential flow: the admittance table's cache
  // Throws Error(Input, "<field>", "<rule> (got <value>)") for a value the code cannot use.
  void validate() const;
};

// Runs one point: the case marched from tau = 0 to Max tau (as taifun-run marches it, without
// writing a history; the in-run analysis of thesis 4.4 does not stop a map's run: the motion
// needs the whole window), its signal w/h at the case's analysis point (Analyse sol. at point
// of Plot points) classified from Skip until tau on (analysis::classify_motion with the case's
// analysis settings), and, over the same window, the largest Lyapunov exponent (Benettin,
// renormalized every lyapunov_interval; piston theory or no aerodynamics only: the memory of
// potential flow is not part of the modal state that can be perturbed). A diverged run is a
// result (motion diverged), not an error. Interrupted when a signal arrives.
PointResult compute_point(const MapPoint& point, const PointOptions& options, Log& log);

// The axes of a map as the map file describes them (identifier, dimension name, unit, values).
std::vector<io::MapAxis> map_axes(const std::vector<Axis>& axes);

// Runs `points` on `threads` workers (0: all cores; negative: an Input error naming "threads");
// `done` is called (under a lock) after each point with the count finished so far. Returns the
// results in the order of `points`. The first error stops the pool (the points finished are passed
// to `done` before) and is rethrown; a signal stops it after the points running (their results are
// still delivered).
// `claim` (if given) is asked first for every point, by the worker about to compute it: false
// skips the point (another process computes it; jobs/point_claims.hpp).
void run_points(const std::vector<const MapPoint*>& points, const PointOptions& options,
                int threads, Log& log,
                const std::function<void(const MapPoint&, const PointResult&)>& done,
                const std::function<bool(const MapPoint&)>& claim = {});

}  // namespace taifun::study
