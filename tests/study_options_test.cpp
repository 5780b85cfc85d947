// Studies honour every run option: a run of a parameter iteration or of a
// critical-value search behaves exactly as the single run with the same options. Each test
// makes a one-point study (study::evaluate, the core of both studies) and the single run with
// one option changed, and compares the kept interim history with the single run's history.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/log.hpp"
#include "input/config.hpp"
#include "input/parameters.hpp"
#include "run/case_run.hpp"
#include "run/simulation.hpp"
#include "io/admittance_cache.hpp"
#include "h5/hdf5.hpp"
#include "study/study.hpp"
#include "test_util.hpp"

using namespace taifun;
namespace fs = std::filesystem;

namespace {

// 2-D pinned panel above the piston-theory flutter onset (lambda/M = 500): the motion grows
// from the initial velocity into the limit cycle, so a divergence bound below its amplitude
// stops the run.
const char* kPiston =
    "Aerodynamic model = 'piston'\nBoundary constraints = 'pinned'\nAspect ratio = 0\n"
    "Mach number = 2\nLambda = 1000\nDensity ratio = 0.02\nNumber of modes = 4\n"
    "Nonlinear = .true.\nZero edge displacement = .true.\nDelta tau = 0.001\nMax tau = 6\n"
    "Initial velocity (1) = 0.01\nOutput to file = .false.\nAnalyse solution = .true.\n"
    "Analyse sol. at point = 3\nAnalysis increment = 500\n";

// A small potential-flow case (M = 2: s_max = 2).
const char* kPotential =
    "Aerodynamic model = 'potential'\nBoundary constraints = 'pinned'\nAspect ratio = 0\n"
    "Mach number = 2\nLambda = 100\nDensity ratio = 0.1\nNumber of modes = 2\n"
    "Nonlinear = .true.\nZero edge displacement = .true.\nDelta tau = 0.002\nMax tau = 0.5\n"
    "Initial velocity (1) = 0.01\nOutput to file = .false.\nAnalyse solution = .true.\n"
    "Analyse sol. at point = 3\n";

struct Histories {
  study::Evaluation study;
  integrate::CaseRunResult single;
  std::string study_file, single_file;
};

// Sets an environment variable for the lifetime of the object.
struct ScopedEnv {
  std::string name;
  ScopedEnv(std::string n, const std::string& value) : name(std::move(n)) {
    ::setenv(name.c_str(), value.c_str(), 1);
  }
  ~ScopedEnv() { ::unsetenv(name.c_str()); }
};

// The single run of `text` with `ro` and the one-point study (Lambda = its input value) with
// the same options.
Histories run_both(const std::string& text, const integrate::CaseRunOptions& ro,
                   const test::TempDir& dir, const std::string& tag) {
  const input::ParameterSet p = input::ParameterSet::parse(text, "case.inp");
  const input::Configuration c = input::configure(p);
  Log log("test", false);
  Histories h;
  study::StudyOptions so;
  so.run = ro;
  so.run.output = dir / (tag + "_study.h5");  // the study file's path, not a run's
  so.threads = 1;
  so.interim_folder = dir / (tag + "_runs");
  const std::vector<study::Evaluation> ev =
      study::evaluate(p, text, "Lambda", {p.get("Lambda").number()}, log, so);
  EXPECT_EQ(ev.size(), 1u);
  h.study = ev.at(0);
  h.study_file = h.study.history;
  integrate::CaseRunOptions single = ro;
  single.output = dir / (tag + "_single.h5");
  single.progress = false;
  h.single = integrate::run_case(c, input::Provenance{p, text}, log, single);
  h.single_file = h.single.output_path;
  return h;
}

std::vector<double> dataset(const std::string& file, const char* name) {
  io::File f = io::File::open_read(file);
  return f.open_dataset(name).read_doubles();
}

// The two histories hold the same motion, bit for bit, and the same run status.
void expect_same_history(const Histories& h) {
  ASSERT_FALSE(h.study_file.empty());
  ASSERT_TRUE(fs::exists(h.study_file)) << h.study_file;
  for (const char* name : {"time", "q", "w"})
    EXPECT_EQ(dataset(h.study_file, name), dataset(h.single_file, name)) << name;
  io::File a = io::File::open_read(h.study_file), b = io::File::open_read(h.single_file);
  EXPECT_EQ(a.string_attr("status"), b.string_attr("status"));
  EXPECT_EQ(a.int_attr("steps"), b.int_attr("steps"));
  EXPECT_EQ(a.double_attr("tau_end"), b.double_attr("tau_end"));
  EXPECT_EQ(a.open_group("model").double_attr("divergence_bound"),
            b.open_group("model").double_attr("divergence_bound"));
  EXPECT_EQ(h.study.status, h.single.summary.status);
  EXPECT_EQ(h.study.steps, h.single.summary.steps);
}

std::size_t entries(const std::string& dir) {
  if (!fs::exists(dir)) return 0;
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    n += e.path().filename().string().rfind("admittance-", 0) == 0;
  return n;
}

}  // namespace

TEST(StudyOptions, DivergenceBound) {
  test::TempDir dir;
  integrate::CaseRunOptions ro;
  ro.progress = false;
  const Histories def = run_both(kPiston, ro, dir, "default");
  expect_same_history(def);
  // Not diverged: it ran past Max tau = 6 until the analysis identified the motion (an analysed
  // run ends then, docs/analysis.md).
  ASSERT_EQ(def.single.summary.status, integrate::Status::Stopped) << def.single.summary.message;
  ASSERT_GE(def.single.summary.tau_end, 6.0);
  // A bound below the motion reached: the single run diverges, so must the study run.
  double wmax = 0;
  for (double v : dataset(def.single_file, "w")) wmax = std::max(wmax, std::abs(v));
  ro.divergence_bound = 0.5 * wmax;
  const Histories low = run_both(kPiston, ro, dir, "low");
  EXPECT_EQ(low.single.summary.status, integrate::Status::Diverged);
  EXPECT_EQ(low.study.status, integrate::Status::Diverged);
  expect_same_history(low);
}

TEST(StudyOptions, OutputEvery) {
  test::TempDir dir;
  integrate::CaseRunOptions ro;
  ro.progress = false;
  ro.output_every = 7;
  const Histories h = run_both(kPiston, ro, dir, "every7");
  expect_same_history(h);
  // Every 7th step (and the last state) only.
  EXPECT_LT(dataset(h.study_file, "time").size(), h.study.steps / 6);
}

TEST(StudyOptions, Provenance) {
  test::TempDir dir;
  const char* argv[] = {"taifun-run", "case.inp", "--threads", "1", nullptr};
  integrate::CaseRunOptions ro;
  ro.progress = false;
  ro.tool = "taifun-test-tool";
  ro.argc = 4;
  ro.argv = argv;
  const Histories h = run_both(kPiston, ro, dir, "prov");
  expect_same_history(h);
  io::File a = io::File::open_read(h.study_file), b = io::File::open_read(h.single_file);
  EXPECT_EQ(a.string_attr("program"), "taifun-test-tool");
  EXPECT_EQ(a.string_attr("program"), b.string_attr("program"));
  EXPECT_EQ(a.string_attr("command_line"), b.string_attr("command_line"));
}

TEST(StudyOptions, CacheDir) {
  test::TempDir dir;
  ScopedEnv env("TAIFUN_CACHE_DIR", dir / "env_cache");
  integrate::CaseRunOptions ro;
  ro.progress = false;
  ro.cache.dir = dir / "cli_cache";
  const Histories h = run_both(kPotential, ro, dir, "cachedir");
  expect_same_history(h);
  EXPECT_EQ(entries(dir / "cli_cache"), 1u);
  EXPECT_EQ(entries(dir / "env_cache"), 0u) << "a study run used $TAIFUN_CACHE_DIR";
}

TEST(StudyOptions, NoCache) {
  test::TempDir dir;
  ScopedEnv env("TAIFUN_CACHE_DIR", dir / "env_cache");
  integrate::CaseRunOptions ro;
  ro.progress = false;
  ro.cache.enabled = false;
  const Histories h = run_both(kPotential, ro, dir, "nocache");
  expect_same_history(h);
  EXPECT_EQ(entries(dir / "env_cache"), 0u) << "a study run wrote the cache despite --no-cache";
}

TEST(StudyOptions, AdmittanceTable) {
  test::TempDir dir;
  ScopedEnv env("TAIFUN_CACHE_DIR", dir / "env_cache");
  const input::ParameterSet p = input::ParameterSet::parse(kPotential, "case.inp");
  const input::Configuration c = input::configure(p);
  // A given table computed with other quadrature settings than the cache's: its kernels differ
  // slightly, so the motion tells which table a run used.
  aero::AccuracyOptions coarse;
  coarse.min_points = 8;
  coarse.points_per_radian = 2;
  auto table = std::make_shared<const aero::AdmittanceTable>(
      aero::compute_admittance(integrate::admittance_spec(c), coarse));
  integrate::CaseRunOptions ro;
  ro.progress = false;
  ro.admittance = table;
  const Histories given = run_both(kPotential, ro, dir, "given");
  expect_same_history(given);
  ro.admittance.reset();
  const Histories cached = run_both(kPotential, ro, dir, "cached");
  EXPECT_NE(dataset(given.study_file, "q"), dataset(cached.study_file, "q"))
      << "the test cannot tell the given table from the cached one";
  EXPECT_EQ(entries(dir / "env_cache"), 1u);

  // A table that does not match the case is refused by the single run and by the study.
  input::ParameterSet other = p;
  other.set_number("Mach number", 3);
  ro.admittance = std::make_shared<const aero::AdmittanceTable>(
      aero::compute_admittance(integrate::admittance_spec(input::configure(other)), coarse));
  EXPECT_THROW(run_both(kPotential, ro, dir, "mismatch"), Error);
  study::StudyOptions so;
  so.run = ro;
  so.threads = 1;
  Log log("test", false);
  try {
    study::evaluate(p, kPotential, "Lambda", {100.0}, log, so);
    ADD_FAILURE() << "the study ran with a table that does not match the case";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--admittance"), std::string::npos) << e.what();
  }
}

TEST(StudyOptions, RunOptionsAreACopy) {
  // Only the output path, verbosity and progress of a study run differ from the study's run
  // options (the HDF5 lock is set by evaluate itself).
  const char* argv[] = {"x", nullptr};
  study::StudyOptions so;
  so.run.output = "study.h5";
  so.run.output_every = 3;
  so.run.divergence_bound = 1e308;
  so.run.tool = "t";
  so.run.argc = 1;
  so.run.argv = argv;
  so.run.cache.enabled = false;
  so.run.cache.dir = "somewhere";
  so.interim_folder = "runs";
  const integrate::CaseRunOptions ro = study::study_run_options(so, 2, 1.5);
  EXPECT_EQ(ro.output, (fs::path("runs") / "run_002_1.5.h5").string());
  EXPECT_FALSE(ro.verbose);
  EXPECT_FALSE(ro.progress);
  EXPECT_EQ(ro.output_every, 3);
  EXPECT_EQ(ro.divergence_bound, 1e308);
  EXPECT_EQ(ro.tool, "t");
  EXPECT_EQ(ro.argv, argv);
  EXPECT_FALSE(ro.cache.enabled);
  EXPECT_EQ(ro.cache.dir, "somewhere");
  so.interim_folder.clear();
  EXPECT_EQ(study::study_run_options(so, 0, 1.0).output, "");
}
