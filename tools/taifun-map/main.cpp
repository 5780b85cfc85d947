// taifun-map: post-flutter maps (docs/maps.md). A case is run at every point of a grid of
// input values; each point's motion (flat, buckled, lco, quasi-periodic, chaotic, diverged)
// and Lyapunov estimate go to a point file, the points are gathered into one CF map file.
// Subcommands (the contract of the Snakemake workflow, workflows/map.smk):
//   plan    the points' keys and values, one line each
//   point   compute one point (by key) into its point file
//   gather  the point files into the map
//   run     compute the missing points on N cores, then gather
// main only parses options and wires library stages (lib/study/map.hpp, lib/io/map_file.hpp).
#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>

#include "core/error.hpp"
#include "core/tool.hpp"
#include "input/cli_options.hpp"
#include "input/load_case.hpp"
#include "io/map_file.hpp"
#include "io/output.hpp"
#include "study/grid.hpp"
#include "study/map.hpp"

namespace fs = std::filesystem;
using namespace taifun;

namespace {

struct Common {
  std::string case_file;
  std::vector<std::string> axes;
  input::LoadOptions load;
};

void add_common(CLI::App& sub, Common& c) {
  sub.add_option("case", c.case_file, "input file (thesis appendix D format)")->required();
  sub.add_option("--axis", c.axes,
                 "an axis 'Identifier=a:b:step' (inclusive) or 'Identifier=v1,v2,...' "
                 "(repeatable; the first is the slowest)")
      ->required();
  sub.add_option("--set", c.load.sets, "override an input line, e.g. --set 'Max tau = 200'");
  input::add_input_policy_flags(sub, c.load);
}

study::MapSpec make_spec(const Common& c) {
  study::MapSpec s;
  s.axes = study::parse_axes(c.axes, "--axis");
  s.case_file = c.case_file;
  s.raw = input::read_input_file(c.case_file);
  s.load = c.load;
  return s;
}

// The first point loaded with its diagnostics reported once (not once per point).
void report_once(const study::MapSpec& spec, const study::MapPoint& p, Log& log) {
  input::report_input(p.loaded, study::with_point_lines(spec.load, p.set_lines), log, false);
}

std::string point_path(const std::string& dir, const std::string& key) {
  return (fs::path(dir) / (key + ".h5")).string();
}

// The point file of `p` when it exists, can be read and was computed from the same case.
// `why` says what is wrong with a file that exists but is not usable.
bool usable_point(const std::string& path, const study::MapPoint& p, study::PointResult& r,
                  std::string& why) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return false;
  try {
    r = io::read_point_file(path);
  } catch (const Error& e) {
    why = e.what();
    return false;
  }
  if (r.key != p.key || r.case_text != p.case_text) {
    why = fmt::format("{}: computed for another case (stored key {}, point {}); stale", path, r.key,
                      r.label);
    return false;
  }
  return true;
}

io::MapFileInfo map_info(const study::MapSpec& spec) {
  return io::MapFileInfo{spec.case_file, spec.raw, spec.load.sets};
}

void fill_identity(study::PointResult& r, const study::MapSpec& spec) {
  r.axis_identifiers.clear();
  for (const auto& a : spec.axes) r.axis_identifiers.push_back(a.identifier);
}

}  // namespace

int main(int argc, char** argv) {
  Tool tool("taifun-map", "taifun-map: post-flutter maps of a case over a grid of input values");
  CLI::App& app = tool.app();
  app.require_subcommand(1);

  Common plan_o, point_o, gather_o, run_o;
  std::string key, point_out, gather_points, gather_out, run_out, run_points;
  int threads = 0;
  study::PointOptions popt;
  bool no_lyapunov = false;

  CLI::App* plan = app.add_subcommand("plan", "print the points: KEY<TAB>Id=value;Id=value");
  add_common(*plan, plan_o);
  CLI::App* point = app.add_subcommand("point", "compute one point into its point file");
  add_common(*point, point_o);
  point->add_option("--key", key, "the point's key (from plan)")->required();
  point->add_option("-o,--output", point_out, "point file, e.g. DIR/KEY.h5")->required();
  CLI::App* gather = app.add_subcommand("gather", "gather the point files into the map");
  add_common(*gather, gather_o);
  gather->add_option("--points", gather_points, "folder of the point files")->required();
  gather->add_option("-o,--output", gather_out, "map file (HDF5, CF)")->required();
  CLI::App* run = app.add_subcommand("run", "compute the missing points, then gather");
  add_common(*run, run_o);
  run->add_option("-o,--output", run_out, "map file (HDF5, CF)")->required();
  run->add_option("--points", run_points, "folder of the point files (default <map stem>.points)");
  run->add_option("-j,--jobs", threads, "points computed at once (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  for (CLI::App* sub : {point, run}) {
    sub->add_flag("--no-lyapunov", no_lyapunov,
                  "skip the Lyapunov estimate (halves the cost of the window)");
    sub->add_option("--lyapunov-interval", popt.lyapunov_interval,
                    "renormalization interval of Benettin's method, in tau")
        ->check(CLI::PositiveNumber);
  }
  for (CLI::App* sub : {plan, point, gather, run})
    tool.add_quiet_flag(sub, "no log on stderr (errors are still shown)");
  app.footer(
      "Exit status: 0 completed (a diverged point is a result), 1 input or usage error (also "
      "gather with missing points), 2 I/O error, 4 internal error, 6 numerical failure, 128+N "
      "stopped by signal N "
      "(run: the finished points are kept; run again to resume).");
  tool.set_interrupted_note("; the finished points are kept (run again to resume)");
  return tool.run(argc, argv, [&](Log& log) {
    popt.lyapunov = !no_lyapunov;
    popt.cache.log = &log;
    if (plan->parsed()) {
      const study::MapSpec spec = make_spec(plan_o);
      const auto points = study::plan(spec, log);
      if (!points.empty()) report_once(spec, points.front(), log);
      std::string out;
      for (const auto& p : points) out += p.key + "\t" + p.label + "\n";
      io::write_text_output("-", out);
      return kExitOk;
    }
    if (point->parsed()) {
      const study::MapSpec spec = make_spec(point_o);
      const std::size_t n = study::point_count(spec.axes);
      for (std::size_t i = 0; i < n; ++i) {
        const study::MapPoint p = study::load_point(spec, i, log);
        if (p.key != key) continue;
        report_once(spec, p, log);
        io::create_parent_directories(point_out);
        study::PointResult r = study::compute_point(p, popt, log);
        fill_identity(r, spec);
        io::write_point_file(point_out, r, "taifun-map", argc, argv);
        log.info(fmt::format("point {} ({}): {}, {:.2f} s", p.key, p.label,
                             analysis::to_string(r.motion), r.runtime));
        return kExitOk;
      }
      throw Error(ErrorKind::Usage, "--key " + key,
                  fmt::format("not a point of this case and grid ({} points; see plan)", n));
    }
    const bool gathering = gather->parsed();
    const study::MapSpec spec = make_spec(gathering ? gather_o : run_o);
    const std::string map_out = gathering ? gather_out : run_out;
    std::string dir = gathering ? gather_points : run_points;
    if (dir.empty()) {
      const fs::path m(map_out);
      dir = (m.parent_path() / (m.stem().string() + ".points")).string();
    }
    io::refuse_output_overwriting_input(map_out, {spec.case_file});
    const auto points = study::plan(spec, log);
    if (!points.empty()) report_once(spec, points.front(), log);
    std::vector<study::PointResult> results(points.size());
    std::vector<const study::MapPoint*> todo;
    std::vector<std::string> stale;
    for (std::size_t i = 0; i < points.size(); ++i) {
      std::string why;
      if (usable_point(point_path(dir, points[i].key), points[i], results[i], why)) continue;
      if (!why.empty()) stale.push_back(why);
      todo.push_back(&points[i]);
    }
    if (gathering) {
      if (!stale.empty())
        throw Error(ErrorKind::Input, dir,
                    fmt::format("{} point file(s) do not match the case: {}{} (run `taifun-map "
                                "run` to recompute them)",
                                stale.size(), stale.front(), stale.size() > 1 ? "; ..." : ""));
      if (!todo.empty()) {
        std::string first;
        for (std::size_t k = 0; k < todo.size() && k < 3; ++k)
          first += (k ? ", " : "") + todo[k]->key;
        throw Error(ErrorKind::Input, dir,
                    fmt::format("{} of {} points missing (first: {}{}); compute them with "
                                "`taifun-map point` or `taifun-map run`",
                                todo.size(), points.size(), first, todo.size() > 3 ? ", ..." : ""));
      }
    } else {
      for (const auto& s : stale) log.warning(s + ": recomputed");
      fs::create_directories(dir);
      io::create_parent_directories(map_out);
      std::mutex hdf5;
      popt.hdf5_lock = &hdf5;
      std::map<const study::MapPoint*, std::size_t> where;
      for (std::size_t i = 0; i < points.size(); ++i) where[&points[i]] = i;
      Progress progress("taifun-map", static_cast<double>(todo.size()),
                        !tool.quiet() && isatty(STDERR_FILENO));
      std::size_t finished = 0;
      const std::size_t reused = points.size() - todo.size();
      log.info(fmt::format("{} points: {} to compute, {} reused from {}", points.size(),
                           todo.size(), reused, dir));
      std::exception_ptr pending;
      try {
        study::run_points(
            todo, popt, threads, log, [&](const study::MapPoint& p, const study::PointResult& r0) {
              study::PointResult r = r0;
              fill_identity(r, spec);
              {
                std::lock_guard<std::mutex> g(hdf5);
                io::write_point_file(point_path(dir, p.key), r, "taifun-map", argc, argv);
              }
              results[where[&p]] = r;
              progress.update(static_cast<double>(++finished));
            });
      } catch (...) {
        pending = std::current_exception();
      }
      progress.finish();
      log.info(fmt::format("computed {} points ({} reused)", finished, reused));
      if (pending) std::rethrow_exception(pending);
    }
    for (auto& r : results) fill_identity(r, spec);
    io::write_map_file(map_out, spec.axes, results, map_info(spec), "taifun-map", argc, argv);
    log.info(fmt::format("map: {} ({} points)", map_out, points.size()));
    return kExitOk;
  });
}
