#pragma once
// Files of taifun-map (docs/maps.md): the point file (one per grid point, DIR/KEY.h5, small:
// the point's identity and results as attributes, no history) and the map file (one array per
// result over the axes, CF, netCDF-4 compatible; layout: schemas/map.json).
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "analysis/motion.hpp"
#include "h5/hdf5.hpp"

namespace taifun::io {

inline constexpr int kMapSchemaVersion = 1;
inline constexpr int kMapPointSchemaVersion = 1;

// Version of what a point computes (classification, Lyapunov estimate, stored fields): part of
// every key (study::point_key), so a program whose results differ never reuses older point files.
// 2: omega [rad per unit tau] replaces frequency [cycles per unit tau].
inline constexpr int kMapResultVersion = 2;

// The result of one point of a map (study::compute_point), as a point file stores it.
struct PointResult {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::string key, case_text, label;
  std::vector<std::string> axis_identifiers;
  std::vector<double> axis_values;
  analysis::Motion motion = analysis::Motion::Undetermined;
  std::string motion_reason;
  double amplitude = kNaN, frequency = kNaN, static_deflection = kNaN, max_deflection = kNaN;
  double mean = kNaN;  // lco: (max + min) / 2
  int peaks_per_period = 0;
  double chaos_k = kNaN;
  double lyapunov = kNaN;
  std::string lyapunov_reason;  // why it is NaN ("" when computed)
  std::string status;           // "completed" or "diverged" (the run, integrate::Status)
  std::string status_message;
  double tau_end = kNaN, from_tau = kNaN;
  std::uint64_t steps = 0;
  double runtime = 0;  // wall seconds of the point
  double xi = kNaN;    // the analysis point
};

// The word of a motion code and back: codes 0..6 = flat buckled lco quasi-periodic chaotic
// diverged undetermined (the map's CF flag_values).
inline constexpr const char* kMotionMeanings =
    "flat buckled lco quasi-periodic chaotic diverged undetermined";
int motion_code(analysis::Motion m);
analysis::Motion motion_from_code(int code);  // Error(Input) outside 0..6

// Run status codes of the map's `status` variable: 0 completed, 1 diverged, 2 missing.
inline constexpr const char* kStatusMeanings = "completed diverged missing";
int status_code(const std::string& status);

// One axis of the map (study::map_axes): a coordinate variable named `name`.
struct MapAxis {
  std::string identifier;  // input identifier, e.g. "Pre-stress Rx"
  std::string name;        // dimension name, e.g. "pre_stress_rx"
  std::string given;       // the axis as given on the command line
  std::string unit;        // CF units ("1" for non-dimensional)
  std::vector<double> values;
};

// Writes a point file atomically (temporary + rename; an interrupted tool never publishes it); a
// FIFO or socket at `path` is replaced, a device refused (OutputOptions::replace_special).
void write_point_file(const std::string& path, const PointResult& r, std::string_view tool,
                      int argc, const char* const* argv);
// Reads a point file. Error(Io) when it cannot be read, Error(Input) when it is no point file
// of this program's result version (its key would not match anyway).
PointResult read_point_file(const std::string& path);
// The same from an open file (e.g. an image in memory); errors name f's display name.
PointResult read_point_file(const File& f);

struct MapFileInfo {
  std::string case_file;          // as given
  std::string raw;                // the case file's text
  std::vector<std::string> sets;  // --set lines
};

// Writes the map atomically: `results` in grid order (row-major over `axes`), all present.
void write_map_file(const std::string& path, const std::vector<MapAxis>& axes,
                    const std::vector<PointResult>& results, const MapFileInfo& info,
                    std::string_view tool, int argc, const char* const* argv);

}  // namespace taifun::io
