// taifun-admittance: compute the potential-flow admittance table (S, D and the memory kernels
// H(s), I(s), thesis eq. 3.36-3.41) of one panel and write it (HDF5, schemas/admittance.json)
// or store it in the admittance cache. main only parses options and wires library stages.
#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "aero/potential/admittance.hpp"
#include "aero/potential_flow.hpp"
#include "core/cli_error.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "core/signals.hpp"
#include "input/case.hpp"
#include "input/cli_options.hpp"
#include "input/load_case.hpp"
#include "input/parameters.hpp"
#include "integrate/admittance_tables.hpp"
#include "io/admittance_cache.hpp"
#include "io/admittance_file.hpp"
#include "io/output.hpp"
#include "taifun/version.hpp"

namespace {

using taifun::Error;
using taifun::ErrorKind;

// "case.inp:12: Mach number", "case.inp (default value): Mach number" for an identifier.
std::string located(const taifun::input::ParameterSet& p, const std::string& file,
                    const std::string& identifier) {
  const taifun::input::Entry* e = p.find(identifier);
  if (e && e->source == taifun::input::Source::File && e->line > 0)
    return fmt::format("{}:{}: {}", e->file, e->line, e->identifier);
  if (e && e->source == taifun::input::Source::Default)
    return fmt::format("{} (default value): {}", file, e->identifier);
  return fmt::format("{}: {}", file, identifier);
}

template <class T>
struct Param {
  T value{};
  std::string where;  // option or located identifier, names the value in errors
  bool set = false;
  void assign(const T& v, std::string w) {
    value = v;
    where = std::move(w);
    set = true;
  }
};

// "12x1", "12X1" or "12".
std::pair<int, int> parse_modes(const std::string& text) {
  const auto bad = [&]() -> std::pair<int, int> {
    throw Error(ErrorKind::Usage, "--modes",
                fmt::format("expected NX or NXxNY, e.g. 12x1 (got '{}')", text));
  };
  const auto x = text.find_first_of("xX");
  auto integer = [&](const std::string& s) {
    if (s.empty() || s.size() > 6 || s.find_first_not_of("0123456789") != std::string::npos) bad();
    return std::stoi(s);
  };
  if (x == std::string::npos) return {integer(text), 1};
  return {integer(text.substr(0, x)), integer(text.substr(x + 1))};
}

// An elapsed-time line on a terminal while the table is computed.
class Ticker {
 public:
  Ticker(std::string label, bool enabled) : label_(std::move(label)) {
    if (!enabled || !isatty(STDERR_FILENO)) return;
    start_ = std::chrono::steady_clock::now();
    thread_ = std::thread([this] {
      std::unique_lock<std::mutex> lk(m_);
      while (!done_) {
        const double t =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
        std::fprintf(stderr, "\r%s ... %.1f s", label_.c_str(), t);
        std::fflush(stderr);
        cv_.wait_for(lk, std::chrono::milliseconds(250));
      }
      std::fprintf(stderr, "\r%*s\r", static_cast<int>(label_.size()) + 16, "");
      std::fflush(stderr);
    });
  }
  ~Ticker() { stop(); }
  void stop() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard<std::mutex> lk(m_);
      done_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }

 private:
  std::string label_;
  std::chrono::steady_clock::time_point start_;
  std::thread thread_;
  std::mutex m_;
  std::condition_variable cv_;
  bool done_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "taifun-admittance: potential-flow admittance table (S, D, H(s), I(s); thesis eq. "
      "3.36-3.41) of a rectangular panel"};
  std::string case_file, output, modes_text, bc_text, cache_dir;
  std::optional<double> mach, aspect, ds;
  std::optional<int> steps, min_points, max_points, threads;
  std::optional<double> ppr;
  bool use_cache = false, print_key = false, quiet = false, version = false;
  taifun::input::LoadOptions load;
  app.add_option("case", case_file,
                 "input file (thesis appendix D format): Mach number, Aspect ratio, Number of "
                 "modes, Spanwise modes, Boundary constraints, Delta s / Number of time steps "
                 "(with their Set flags); options override it");
  app.add_option("--mach", mach, "Mach number M > 1");
  app.add_option("--aspect-ratio", aspect, "a/b (0: the 2-D panel)");
  app.add_option("--modes", modes_text, "modes NX or NXxNY (streamwise x spanwise), e.g. 12x1");
  app.add_option("--bc", bc_text,
                 "edges: pinned | clamped (default: the input file, else clamped)");
  app.add_option("--ds", ds,
                 "step of s = U t / a (default: the input file's Delta s with Set delta s, else "
                 "Delta tau sqrt(Lambda / Density ratio), eq. 4.1; without a file 0.01)");
  app.add_option("--steps", steps, "number of steps (0: up to s_max = M/(M-1))");
  app.add_option("--min-points", min_points, "angle quadrature: minimum nodes per piece (20)");
  app.add_option("--points-per-radian", ppr, "angle quadrature: nodes per radian of phase (0.6)");
  app.add_option("--max-points", max_points, "angle quadrature: maximum nodes per piece (2000)");
  app.add_option("--threads", threads, "worker threads (0: all cores; default 2)");
  app.add_option("-o,--output", output, "table file (HDF5), '-' for stdout");
  app.add_flag("--cache", use_cache,
               "serve the table from / store it into the admittance cache "
               "(${TAIFUN_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/taifun})");
  app.add_option("--cache-dir", cache_dir, "cache directory (implies --cache)");
  app.add_flag("--print-key", print_key, "print the cache key of the table on stdout");
  app.add_flag("-q,--quiet", quiet,
               "no log on stderr (errors and warnings about ignored input are still shown)");
  taifun::input::add_input_policy_flags(app, load);
  app.add_flag("--version", version, "print the version and exit");
  app.footer(
      "At least one of -o, --cache, --print-key. Without an input file --mach, --modes and "
      "--aspect-ratio are required.\n"
      "Exit status: 0 done, 1 usage/input error (nothing computed), 2 I/O error, 4 internal "
      "error.");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return taifun::cli_exit(app, e, "taifun-admittance");
  }
  if (version) {
    std::cout << "taifun-admittance " << taifun::kVersion << " (" << taifun::kGitCommit << ")\n";
    return 0;
  }
  taifun::Log log("taifun-admittance", !quiet);
  taifun::install_signal_handlers();
  try {
    taifun::io::refuse_output_overwriting_input(output, {case_file});
    if (!cache_dir.empty()) use_cache = true;
    if (output.empty() && !use_cache && !print_key)
      throw Error(ErrorKind::Usage, "-o", "no output: give -o FILE, -o - or --cache (see --help)");
    if (print_key && output == "-")
      throw Error(ErrorKind::Usage, "--print-key", "stdout carries the HDF5 output with -o -");
    if (output == "-" && isatty(STDOUT_FILENO))
      throw Error(ErrorKind::Io, "-", "refusing to write binary HDF5 to a terminal");

    Param<double> p_mach, p_aspect, p_ds;
    Param<int> p_nx, p_ny, p_steps;
    Param<taifun::modes::Edge> p_edges;
    p_edges.assign(taifun::modes::Edge::Clamped, "--bc");
    p_steps.assign(0, "--steps");
    p_ds.assign(0.01, "--ds");

    if (!case_file.empty()) {
      const taifun::input::LoadedCase loaded = taifun::input::load_case(case_file, load, log);
      taifun::input::report_input(loaded, load, log, false);
      const taifun::input::ParameterSet& params = loaded.parameters;
      const taifun::input::Case& c = loaded.c;
      auto at = [&](const char* id) { return located(params, case_file, id); };
      p_mach.assign(c.mach, at("Mach number"));
      p_aspect.assign(c.aspect_ratio, at("Aspect ratio"));
      p_nx.assign(c.modes_x, at("Number of modes"));
      p_ny.assign(c.modes_y, at("Spanwise modes"));
      p_edges.assign(c.bc, at("Boundary constraints"));
      if (c.admittance.set_ds) {
        p_ds.assign(c.admittance.ds, at("Delta s"));
      } else {
        // Thesis eq. (4.1): the run's step in s is ds = dtau sqrt(lambda / mu).
        const double natural =
            c.mu > 0 ? taifun::aero::aerodynamic_step(c.dtau, {c.mach, c.lambda, c.mu}) : 0.0;
        p_ds.assign(natural,
                    fmt::format("{}: Delta s (Set delta s = .false.: natural ds = Delta tau "
                                "sqrt(Lambda / Density ratio) = {} sqrt({} / {}), eq. 4.1)",
                                case_file, c.dtau, c.lambda, c.mu));
      }
      if (c.admittance.set_nsteps) p_steps.assign(c.admittance.nsteps, at("Number of time steps"));
    }
    if (mach) p_mach.assign(*mach, "--mach");
    if (aspect) p_aspect.assign(*aspect, "--aspect-ratio");
    if (!modes_text.empty()) {
      const auto [nx, ny] = parse_modes(modes_text);
      p_nx.assign(nx, "--modes");
      p_ny.assign(ny, "--modes");
    }
    if (!bc_text.empty()) {
      if (const auto e = taifun::modes::parse_edge(bc_text))
        p_edges.assign(*e, "--bc");
      else
        throw Error(ErrorKind::Usage, "--bc",
                    fmt::format("must be {} (got '{}')", taifun::modes::edge_words(), bc_text));
    }
    if (ds) p_ds.assign(*ds, "--ds");
    if (steps) p_steps.assign(*steps, "--steps");

    for (auto* p : {&p_mach, &p_aspect})
      if (!p->set)
        throw Error(ErrorKind::Usage, p == &p_mach ? "--mach" : "--aspect-ratio",
                    "required without an input file");
    if (!p_nx.set) throw Error(ErrorKind::Usage, "--modes", "required without an input file");
    auto kind = [](const std::string& where) {
      return where.rfind("--", 0) == 0 ? ErrorKind::Usage : ErrorKind::Input;
    };
    auto check = [&](bool ok, const std::string& where, const std::string& why) {
      if (!ok) throw Error(kind(where), where, why);
    };
    check(std::isfinite(p_mach.value) && p_mach.value > 1, p_mach.where,
          fmt::format("must be > 1 for the potential-flow kernels (got {})", p_mach.value));
    check(std::isfinite(p_aspect.value) && p_aspect.value >= 0, p_aspect.where,
          fmt::format("must be >= 0 (got {})", p_aspect.value));
    check(p_nx.value >= 1 && p_nx.value <= 1024, p_nx.where,
          fmt::format("streamwise modes must be 1..1024 (got {})", p_nx.value));
    check(p_ny.value >= 1 && p_ny.value <= 256, p_ny.where,
          fmt::format("spanwise modes must be 1..256 (got {})", p_ny.value));
    check(p_aspect.value > 0 || p_ny.value == 1, p_ny.where,
          fmt::format("the 2-D panel (aspect ratio 0) has 1 spanwise mode (got {})", p_ny.value));
    check(std::isfinite(p_ds.value) && p_ds.value > 0, p_ds.where,
          fmt::format("must be > 0 (got {})", p_ds.value));
    const double smax = taifun::aero::admittance_memory_length(p_mach.value);
    check(p_steps.value >= 0, p_steps.where, fmt::format("must be >= 0 (got {})", p_steps.value));
    check(p_steps.value == 0 || p_steps.value * p_ds.value >= smax * (1.0 - 1e-12), p_steps.where,
          fmt::format(
              "{} steps of ds = {} reach s = {:.6g}, short of s_max = M/(M-1) = {:.6g} (the memory "
              "would be truncated; 0 = up to s_max)",
              p_steps.value, p_ds.value, p_steps.value * p_ds.value, smax));
    const double rows = taifun::aero::admittance_rows(p_mach.value, p_ds.value, p_steps.value);
    check(rows <= taifun::aero::kMaxAdmittanceRows, p_ds.where,
          fmt::format("ds = {} needs {:.0f} steps up to s_max = {:.6g} (limit {:g})", p_ds.value,
                      rows, smax, taifun::aero::kMaxAdmittanceRows));

    taifun::aero::AccuracyOptions acc;
    if (min_points) acc.min_points = *min_points;
    if (ppr) acc.points_per_radian = *ppr;
    if (max_points) acc.max_points = *max_points;
    if (threads) acc.threads = *threads;
    check(acc.min_points >= 1, "--min-points",
          fmt::format("must be >= 1 (got {})", acc.min_points));
    check(std::isfinite(acc.points_per_radian) && acc.points_per_radian >= 0, "--points-per-radian",
          fmt::format("must be >= 0 (got {})", acc.points_per_radian));
    check(acc.max_points >= acc.min_points, "--max-points",
          fmt::format("must be >= --min-points ({}) (got {})", acc.min_points, acc.max_points));
    check(acc.threads >= 0, "--threads", fmt::format("must be >= 0 (got {})", acc.threads));

    taifun::aero::AdmittanceSpec spec;
    spec.mach = p_mach.value;
    spec.aspect_ratio = p_aspect.value;
    spec.edges = p_edges.value;
    spec.nx = p_nx.value;
    spec.ny = p_ny.value;
    spec.ds = p_ds.value;
    spec.nsteps = p_steps.value;
    const std::string key = taifun::io::cache_key(spec, acc);
    if (print_key) taifun::io::write_text_output("-", key + "\n");  // checked
    if (output.empty() && !use_cache) return taifun::kExitOk;

    const auto describe = [&](long n) {
      return fmt::format("{}x{} {} modes, M = {}, a/b = {}, ds = {}, {} steps (s_max = {:.6g})",
                         spec.nx, spec.ny, taifun::modes::to_string(spec.edges), spec.mach,
                         spec.aspect_ratio, spec.ds, n, smax);
    };
    const auto t0 = std::chrono::steady_clock::now();
    taifun::aero::AdmittanceTable table;
    std::string origin = "computed";
    {
      Ticker ticker(
          fmt::format("taifun-admittance: computing {}x{} {}, M = {}, {} steps", spec.nx, spec.ny,
                      taifun::modes::to_string(spec.edges), spec.mach, static_cast<long>(rows)),
          !quiet);
      if (use_cache) {
        taifun::io::CacheOptions co;
        co.dir = cache_dir;
        co.log = &log;
        table = taifun::integrate::load_or_compute(spec, acc, co, &origin);
      } else {
        table = taifun::aero::compute_admittance(spec, acc);
      }
    }
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::string what = describe(table.spec.nsteps);
    if (use_cache) {
      taifun::io::CacheOptions co;
      co.dir = cache_dir;
      const std::string path = taifun::io::cache_path(spec, acc, co);
      log.info(origin == "cache"
                   ? fmt::format("{}: from the cache {} ({:.3g} s)", what, path, secs)
                   : fmt::format("{}: computed in {:.3g} s, cached as {}", what, secs, path));
    } else {
      log.info(fmt::format("{}: computed in {:.3g} s (key {})", what, secs, key));
    }
    if (!output.empty()) {
      taifun::io::AtomicOutput out(output);
      taifun::io::write_provenance(out.file(), "taifun-admittance", argc, argv,
                                   "TAIFUN admittance functions");
      if (!case_file.empty()) out.file().set_string_attr("input_file", case_file);
      taifun::io::write_admittance(out.file(), table, acc);
      out.commit();
      if (output != "-") log.info(fmt::format("written to {}", output));
    }
    return taifun::kExitOk;
  } catch (const taifun::Interrupted& e) {
    log.error(e.what());
    return taifun::interrupt_exit_code(taifun::kExitIo);
  } catch (const Error& e) {
    log.error(e.what());
    return taifun::interrupt_exit_code(taifun::exit_code(e.kind()));
  } catch (const std::filesystem::filesystem_error& e) {
    log.error(taifun::io::filesystem_error_text(e));
    return taifun::kExitIo;
  } catch (const std::exception& e) {
    log.error(std::string("internal error: ") + e.what());
    return taifun::kExitInternal;
  }
}
