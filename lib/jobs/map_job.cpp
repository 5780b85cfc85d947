#include "jobs/map_job.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <mutex>
#include <system_error>

#include "core/error.hpp"
#include "io/map_file.hpp"
#include "core/limits.hpp"
#include "core/signals.hpp"
#include "h5/output.hpp"
#include "study/grid.hpp"
#include "jobs/point_claims.hpp"

namespace taifun::study {

namespace fs = std::filesystem;

namespace {

MapSpec make_spec(const MapRequest& c) {
  study::MapSpec s;
  s.axes = study::parse_axes(c.axes, "--axis");
  refuse_sets_on_axes(c.load.sets, s.axes, "--axis");
  s.case_file = c.case_file;
  s.raw = input::read_input_file(c.case_file);
  s.load = c.load;
  refuse_missing_indices(s.axes, base_parameters(s.raw, s.case_file, s.load), "--axis");
  s.limits = process_limits();
  return s;
}

// The first point loaded with its diagnostics reported once (not once per point).
void report_once(const study::MapSpec& spec, const study::MapPoint& p, Log& log) {
  input::report_input(p.loaded, study::with_point_lines(spec.load, p.set_lines), log, false);
  if (!p.step_note.empty()) log.info(fmt::format("point {} ({}): {}", p.index, p.label, p.step_note));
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

// plan: the points' keys and values on stdout.
void plan_command(const MapRequest& q, Log& log) {
  const MapSpec spec = make_spec(q);
  const auto points = plan(spec, log);
  if (!points.empty()) report_once(spec, points.front(), log);
  std::string out;
  for (const auto& p : points) out += p.key + "\t" + p.label + "\n";
  io::write_text_output("-", out);
}

// point: the point of --key computed into its point file.
void point_command(const MapRequest& q, const PointOptions& popt, Log& log) {
  const MapSpec spec = make_spec(q);
  const std::size_t n = point_count(spec.axes);
  for (std::size_t i = 0; i < n; ++i) {
    const MapPoint p = load_point(spec, i, log);
    if (p.key != q.key) continue;
    report_once(spec, p, log);
    io::create_parent_directories(q.output);
    PointResult r = compute_point(p, popt, log);
    fill_identity(r, spec);
    io::write_point_file(q.output, r, "taifun-map", q.argc, q.argv);
    log.info(fmt::format("point {} ({}): {}, {:.2f} s", p.key, p.label,
                         analysis::to_string(r.motion), r.runtime));
    return;
  }
  throw Error(ErrorKind::Usage, "--key " + q.key,
              fmt::format("not a point of this case and grid ({} points; see plan)", n));
}

// gather: every point file must be there and match the case.
void refuse_incomplete(const std::string& dir, const std::vector<std::string>& stale,
                       const std::vector<const MapPoint*>& todo, std::size_t total) {
  if (!stale.empty())
    throw Error(ErrorKind::Input, dir,
                fmt::format("{} point file(s) do not match the case: {}{} (run `taifun-map "
                            "run` to recompute them)",
                            stale.size(), stale.front(), stale.size() > 1 ? "; ..." : ""));
  if (!todo.empty()) {
    std::string first;
    for (std::size_t k = 0; k < todo.size() && k < 3; ++k) first += (k ? ", " : "") + todo[k]->key;
    throw Error(ErrorKind::Input, dir,
                fmt::format("{} of {} points missing (first: {}{}); compute them with "
                            "`taifun-map point` or `taifun-map run`",
                            todo.size(), total, first, todo.size() > 3 ? ", ..." : ""));
  }
}

// run: the missing and stale points computed (each written as it finishes, so that an
// interrupted run keeps them) into `results`. A point claimed by another `taifun-map run` of the
// same folder (jobs/point_claims.hpp) is left to it: once its claim is released, its file is
// read, or the point computed here when the other run failed or died without writing it.
void compute_missing(const MapRequest& q, const MapSpec& spec, PointOptions popt,
                     const std::string& dir, const std::vector<MapPoint>& points,
                     const std::vector<const MapPoint*>& todo,
                     const std::vector<std::string>& stale, std::vector<PointResult>& results,
                     Log& log) {
  for (const auto& s : stale) log.warning(s + ": recomputed");
  fs::create_directories(dir);
  io::create_parent_directories(q.output);
  std::map<const MapPoint*, std::size_t> where;
  for (std::size_t i = 0; i < points.size(); ++i) where[&points[i]] = i;
  Progress progress("taifun-map", static_cast<double>(todo.size()),
                    q.progress && isatty(STDERR_FILENO));
  std::size_t finished = 0, shared = 0;
  const std::size_t reused = points.size() - todo.size();
  log.info(fmt::format("{} points: {} to compute, {} reused from {}", points.size(), todo.size(),
                       reused, dir));
  PointClaims claims(dir);
  std::mutex elsewhere_mutex;
  std::vector<const MapPoint*> elsewhere;  // claimed by another run
  // A worker about to compute a point: claimed by another run, it is left to it; claimed here
  // but written meanwhile by another run (which finished it after this run's plan), it is read.
  auto claim = [&](const MapPoint& p) {
    if (!claims.try_claim(p.key)) {
      const std::lock_guard<std::mutex> g(elsewhere_mutex);
      elsewhere.push_back(&p);
      return false;
    }
    std::string why;
    PointResult r;
    if (!usable_point(point_path(dir, p.key), p, r, why)) return true;
    claims.release(p.key);
    const std::lock_guard<std::mutex> g(elsewhere_mutex);
    results[where.at(&p)] = std::move(r);
    progress.update(static_cast<double>(finished + ++shared));
    return false;
  };
  auto done = [&](const MapPoint& p, const PointResult& r0) {
    PointResult r = r0;
    fill_identity(r, spec);
    io::write_point_file(point_path(dir, p.key), r, "taifun-map", q.argc, q.argv);
    claims.release(p.key);
    const std::lock_guard<std::mutex> g(elsewhere_mutex);
    results[where.at(&p)] = r;
    progress.update(static_cast<double>(++finished + shared));
  };
  std::exception_ptr pending;
  try {
    run_points(todo, popt, q.threads, log, done, claim);
    while (!elsewhere.empty()) {
      std::vector<const MapPoint*> mine, waiting;
      for (const MapPoint* p : elsewhere) {
        if (!claims.try_claim(p->key)) {
          waiting.push_back(p);
          continue;
        }
        std::string why;
        if (usable_point(point_path(dir, p->key), *p, results[where.at(p)], why)) {
          claims.release(p->key);
          progress.update(static_cast<double>(finished + ++shared));
        } else {
          mine.push_back(p);  // the other run stopped without it
        }
      }
      if (!mine.empty()) run_points(mine, popt, q.threads, log, done);
      if (!waiting.empty() && waiting.size() == elsewhere.size())
        log.info(fmt::format("{} point(s) are being computed by another taifun-map run (pid "
                             "{}); waiting for them",
                             waiting.size(), claims.holder(waiting.front()->key)));
      elsewhere = std::move(waiting);
      // Poll (a blocking lock would not see a signal): the other run's points take seconds.
      for (int k = 0; k < 20 && !elsewhere.empty(); ++k) {
        throw_if_interrupted();
        ::usleep(10000);
      }
    }
  } catch (...) {
    pending = std::current_exception();
  }
  progress.finish();
  log.info(fmt::format("computed {} points ({} reused{})", finished, reused,
                       shared ? fmt::format(", {} computed by another run", shared) : ""));
  if (pending) std::rethrow_exception(pending);
}

// gather and run: the usable point files, the others computed (run) or refused (gather), then
// the map.
void map_command(const MapRequest& q, const PointOptions& popt, Log& log) {
  std::string dir = q.points_dir;
  // A device or FIFO as the map (-o /dev/null, -o /dev/stdout) has no folder beside it for the
  // point files: they would go to /dev/null.points.
  if (dir.empty() && io::is_special_target(q.output))
    throw Error(ErrorKind::Usage, "-o " + q.output,
                "is a device or FIFO: give --points DIR for the point files");
  const MapSpec spec = make_spec(q);
  if (dir.empty()) {
    const fs::path m(q.output);
    dir = (m.parent_path() / (m.stem().string() + ".points")).string();
  }
  io::refuse_output_overwriting_input(q.output, {spec.case_file});
  const auto points = plan(spec, log);
  if (!points.empty()) report_once(spec, points.front(), log);
  std::vector<PointResult> results(points.size());
  std::vector<const MapPoint*> todo;
  std::vector<std::string> stale;
  for (std::size_t i = 0; i < points.size(); ++i) {
    std::string why;
    if (usable_point(point_path(dir, points[i].key), points[i], results[i], why)) continue;
    if (!why.empty()) stale.push_back(why);
    todo.push_back(&points[i]);
  }
  if (q.command == MapCommand::Gather)
    refuse_incomplete(dir, stale, todo, points.size());
  else
    compute_missing(q, spec, popt, dir, points, todo, stale, results, log);
  for (auto& r : results) fill_identity(r, spec);
  io::write_map_file(q.output, map_axes(spec.axes), results, map_info(spec), "taifun-map", q.argc,
                     q.argv);
  log.info(fmt::format("map: {} ({} points)", q.output, points.size()));
}

}  // namespace

int run_map(const MapRequest& q, Log& log) {
  PointOptions popt = q.point;
  popt.cache.log = &log;
  switch (q.command) {
    case MapCommand::Plan:
      plan_command(q, log);
      break;
    case MapCommand::Point:
      point_command(q, popt, log);
      break;
    case MapCommand::Gather:
    case MapCommand::Run:
      map_command(q, popt, log);
      break;
  }
  return kExitOk;
}

}  // namespace taifun::study
