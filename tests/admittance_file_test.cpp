// The admittance-table file (lib/io/admittance_file.hpp) and the admittance cache
// (lib/io/admittance_cache.hpp): round trip, stable keys, rejection of damaged files, the
// mismatch messages, and cache hits / misses / damaged entries. Interop (h5py, xarray, ncdump,
// schema) is checked on the real tool output in tests/cli/taifun_admittance.sh.
#include "io/admittance_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "aero/potential/admittance.hpp"
#include "core/error.hpp"
#include "cache/policy.hpp"
#include "io/admittance_cache.hpp"
#include "h5/hdf5.hpp"
#include "h5/output.hpp"
#include "test_util.hpp"

namespace {

namespace fs = std::filesystem;
using namespace taifun;
using aero::AccuracyOptions;
using aero::AdmittanceSpec;
using aero::AdmittanceTable;
using modes::Edge;

using taifun::test::TempDir;

// Sets an environment variable for the scope of a test and restores it.
struct EnvVar {
  std::string name;
  std::optional<std::string> old;
  EnvVar(std::string n, const char* value) : name(std::move(n)) {
    if (const char* v = std::getenv(name.c_str())) old = v;
    if (value)
      ::setenv(name.c_str(), value, 1);
    else
      ::unsetenv(name.c_str());
  }
  ~EnvVar() {
    if (old)
      ::setenv(name.c_str(), old->c_str(), 1);
    else
      ::unsetenv(name.c_str());
  }
};

// Small, fast tables: 2-D 3 modes at M = 2 (s_max = 2, 40 steps), 3-D 2x2 clamped.
AdmittanceSpec small_2d() {
  AdmittanceSpec s;
  s.mach = 2.0;
  s.aspect_ratio = 0.0;
  s.edges = Edge::Pinned;
  s.modes_x = 3;
  s.modes_y = 1;
  s.ds = 0.05;
  return s;
}
AdmittanceSpec small_3d() {
  AdmittanceSpec s;
  s.mach = 1.5;
  s.aspect_ratio = 1.0;
  s.edges = Edge::Clamped;
  s.modes_x = 2;
  s.modes_y = 2;
  s.ds = 0.1;
  return s;
}

void write_file(const std::string& path, const AdmittanceTable& t, const AccuracyOptions& acc) {
  io::AtomicOutput out(path);
  const char* argv[] = {"admittance_file_test", nullptr};
  io::write_provenance(out.file(), "admittance_file_test", 1, argv, "TAIFUN admittance test");
  io::write_admittance(out.file(), t, acc);
  out.commit();
}

AdmittanceTable read_file(const std::string& path, io::AdmittanceFileInfo* info = nullptr) {
  io::File f = io::File::open_read(path);
  return io::read_admittance(f, info);
}

// The message of the Error(Io) that reading `path` throws ("" if none).
std::string read_error(const std::string& path) {
  return test::io_error_of([&] { read_file(path); });
}

void expect_same(const AdmittanceTable& a, const AdmittanceTable& b) {
  EXPECT_EQ(a.spec.mach, b.spec.mach);
  EXPECT_EQ(a.spec.aspect_ratio, b.spec.aspect_ratio);
  EXPECT_EQ(a.spec.edges, b.spec.edges);
  EXPECT_EQ(a.spec.modes_x, b.spec.modes_x);
  EXPECT_EQ(a.spec.modes_y, b.spec.modes_y);
  EXPECT_EQ(a.spec.ds, b.spec.ds);
  EXPECT_EQ(a.spec.nsteps, b.spec.nsteps);
  EXPECT_EQ(a.s_max, b.s_max);
  EXPECT_EQ(a.s, b.s);
  EXPECT_EQ(a.H, b.H);  // bit-identical
  EXPECT_EQ(a.I, b.I);
  EXPECT_EQ(a.S, b.S);
  EXPECT_EQ(a.D, b.D);
}

TEST(AdmittanceFile, RoundTripIsExact) {
  TempDir tmp;
  AccuracyOptions acc;
  acc.min_points = 24;
  acc.points_per_radian = 0.7;
  acc.max_points = 1500;
  for (const AdmittanceSpec& sp : {small_2d(), small_3d()}) {
    const AdmittanceTable t = aero::compute_admittance(sp, acc);
    const std::string path = tmp / "t.h5";
    write_file(path, t, acc);
    io::AdmittanceFileInfo info;
    const AdmittanceTable r = read_file(path, &info);
    expect_same(t, r);
    EXPECT_EQ(info.accuracy.min_points, 24);
    EXPECT_EQ(info.accuracy.points_per_radian, 0.7);
    EXPECT_EQ(info.accuracy.max_points, 1500);
    EXPECT_EQ(info.algorithm_version, io::kAdmittanceAlgorithmVersion);
    EXPECT_EQ(info.cache_key, io::cache_key(sp, acc));
    // The kernels are not trivially zero (the file really carries data).
    double hmax = 0;
    for (double v : r.H) hmax = std::max(hmax, std::abs(v));
    EXPECT_GT(hmax, 1e-3);
  }
}

TEST(AdmittanceFile, RootAttributesDescribeTheTable) {
  TempDir tmp;
  const AdmittanceTable t = aero::compute_admittance(small_3d());
  write_file(tmp / "t.h5", t, {});
  io::File f = io::File::open_read(tmp / "t.h5");
  EXPECT_EQ(f.string_attr("taifun_file_kind"), "admittance");
  EXPECT_EQ(f.int_attr("taifun_schema_version"), io::kAdmittanceSchemaVersion);
  EXPECT_EQ(f.string_attr("edges"), "clamped");
  EXPECT_EQ(f.int_attr("nsteps"), 30);  // ceil(3 / 0.1)
  EXPECT_EQ(f.double_attr("s_max"), 3.0);
  EXPECT_EQ(f.string_attr("Conventions"), "CF-1.8");
  EXPECT_EQ(f.string_attr("cache_key_text"), io::cache_key_text(small_3d(), {}));
  EXPECT_EQ(f.open_dataset("H").dims(), (io::Dims{31, 4, 4}));
  EXPECT_EQ(f.open_dataset("mode_n").read_ints(), (std::vector<std::int64_t>{1, 1, 2, 2}));
  EXPECT_EQ(f.open_dataset("mode_m").read_ints(), (std::vector<std::int64_t>{1, 2, 1, 2}));
}

TEST(AdmittanceFile, KeyIsStableAndCoversEveryParameter) {
  AdmittanceSpec sp;
  sp.mach = 1.2;
  sp.aspect_ratio = 0.0;
  sp.edges = Edge::Pinned;
  sp.modes_x = 12;
  sp.modes_y = 1;
  sp.ds = 0.01;
  const AccuracyOptions acc;
  EXPECT_EQ(io::cache_key_text(sp, acc),
            "taifun admittance table\nalgorithm_version=1\nmach=1.2\naspect_ratio=0\n"
            "edges=pinned\nnx=12\nny=1\nds=0.01\nnsteps=600\nmin_points=20\n"
            "points_per_radian=0.59999999999999998\nmax_points=2000\n");
  // Fixed: a change of this value invalidates every cache (bump the algorithm version instead
  // of changing the canonical text). A field that exists only away from 0 (flow_angle, the
  // edge stiffness) adds its line only there, so this key is that of every earlier version.
  EXPECT_EQ(io::cache_key(sp, acc), "eb8ec1f75d48aaad");
  // FNV-1a 64 reference vectors.
  EXPECT_EQ(io::fnv1a64_hex(""), "cbf29ce484222325");
  EXPECT_EQ(io::fnv1a64_hex("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(io::fnv1a64_hex("foobar"), "85944171f73967e8");

  const std::string base = io::cache_key(sp, acc);
  // nsteps = 0 is resolved: the explicit ceil(s_max/ds) is the same table.
  AdmittanceSpec explicit_steps = sp;
  explicit_steps.nsteps = 600;
  EXPECT_EQ(io::cache_key(explicit_steps, acc), base);
  AccuracyOptions more_threads = acc;
  more_threads.threads = 7;  // does not change the values
  EXPECT_EQ(io::cache_key(sp, more_threads), base);
  AdmittanceSpec negzero = sp;
  negzero.aspect_ratio = -0.0;
  EXPECT_EQ(io::cache_key(negzero, acc), base);

  std::vector<std::string> keys{base};
  auto vary = [&](auto change) {
    AdmittanceSpec s = sp;
    AccuracyOptions a = acc;
    change(s, a);
    keys.push_back(io::cache_key(s, a));
  };
  vary([](AdmittanceSpec& s, AccuracyOptions&) { s.mach = 1.2000000000000002; });
  vary([](AdmittanceSpec& s, AccuracyOptions&) { s.aspect_ratio = 0.5; });
  vary([](AdmittanceSpec& s, AccuracyOptions&) { s.edges = Edge::Clamped; });
  vary([](AdmittanceSpec& s, AccuracyOptions&) { s.modes_x = 11; });
  vary([](AdmittanceSpec& s, AccuracyOptions&) {
    s.aspect_ratio = 1;
    s.modes_y = 2;
  });
  vary([](AdmittanceSpec& s, AccuracyOptions&) { s.ds = 0.0100001; });
  vary([](AdmittanceSpec& s, AccuracyOptions&) { s.nsteps = 601; });
  vary([](AdmittanceSpec&, AccuracyOptions& a) { a.min_points = 21; });
  vary([](AdmittanceSpec&, AccuracyOptions& a) { a.points_per_radian = 0.61; });
  vary([](AdmittanceSpec&, AccuracyOptions& a) { a.max_points = 2001; });
  for (std::size_t i = 0; i < keys.size(); ++i)
    for (std::size_t j = i + 1; j < keys.size(); ++j)
      EXPECT_NE(keys[i], keys[j]) << "variation " << i << " and " << j;

  AdmittanceSpec subsonic = sp;
  subsonic.mach = 0.9;
  EXPECT_THROW(io::cache_key(subsonic, acc), Error);
}

TEST(AdmittanceFile, DamagedFilesAreRejectedNamingTheFile) {
  TempDir tmp;
  const AccuracyOptions acc;
  const AdmittanceTable t = aero::compute_admittance(small_2d(), acc);
  const std::string good = tmp / "good.h5";
  write_file(good, t, acc);
  ASSERT_EQ(read_error(good), "");

  // Truncated.
  const std::string trunc = tmp / "trunc.h5";
  fs::copy_file(good, trunc);
  fs::resize_file(trunc, fs::file_size(good) / 2);
  EXPECT_NE(read_error(trunc).find("trunc.h5"), std::string::npos) << read_error(trunc);

  auto altered = [&](const std::string& name, auto change) {
    const std::string p = tmp / name;
    fs::copy_file(good, p, fs::copy_options::overwrite_existing);
    {
      io::File f = io::File::open_rw(p);
      change(f);
    }
    return p;
  };
  // Flipped key.
  std::string p = altered("key.h5", [](io::File& f) {
    std::string k = f.string_attr("cache_key");
    k[0] = k[0] == '0' ? '1' : '0';
    f.set_string_attr("cache_key", k);
  });
  std::string msg = read_error(p);
  EXPECT_NE(msg.find("key.h5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cache_key"), std::string::npos) << msg;
  // A parameter changed behind the key's back.
  msg = read_error(altered("acc.h5", [](io::File& f) { f.set_int_attr("min_points", 21); }));
  EXPECT_NE(msg.find("does not match the stored parameters"), std::string::npos) << msg;
  msg = read_error(altered("mach.h5", [](io::File& f) { f.set_double_attr("mach", 2.5); }));
  EXPECT_NE(msg.find("mach.h5: s_max = 2 does not equal the memory length of the spec"), std::string::npos) << msg;
  // nsteps changed consistently with the key: the dimensions no longer fit.
  msg = read_error(altered("steps.h5", [](io::File& f) {
    AdmittanceSpec s = small_2d();
    s.nsteps = 45;
    f.set_int_attr("nsteps", 45);
    f.set_string_attr("cache_key", io::cache_key(s, {}));
  }));
  EXPECT_NE(msg.find("steps.h5: dataset 's' has dimensions [41], expected [46]"), std::string::npos)
      << msg;
  // Wrong kind and schema version.
  msg = read_error(
      altered("kind.h5", [](io::File& f) { f.set_string_attr("taifun_file_kind", "history"); }));
  EXPECT_NE(msg.find("kind.h5: not a TAIFUN admittance file"), std::string::npos) << msg;
  msg = read_error(
      altered("ver.h5", [](io::File& f) { f.set_int_attr("taifun_schema_version", 99); }));
  EXPECT_NE(msg.find("ver.h5: admittance schema version 99"), std::string::npos) << msg;
  // A non-finite kernel value.
  AdmittanceTable bad = t;
  bad.I[7] = std::numeric_limits<double>::quiet_NaN();
  write_file(tmp / "nan.h5", bad, acc);
  msg = read_error(tmp / "nan.h5");
  EXPECT_NE(msg.find("nan.h5: dataset 'I' holds a non-finite value"), std::string::npos) << msg;
}

TEST(AdmittanceFile, DescribeMismatch) {
  AdmittanceSpec table;
  table.mach = 1.2;
  table.aspect_ratio = 0;
  table.modes_x = 12;
  table.modes_y = 1;
  table.ds = 0.01;
  AdmittanceSpec run = table;
  run.ds = 0.013;  // ds and nsteps may differ: the run interpolates
  run.nsteps = 900;
  EXPECT_EQ(io::describe_mismatch(run, table), "");
  run.mach = 1.2 * (1 + 1e-13);
  EXPECT_EQ(io::describe_mismatch(run, table), "");
  run.mach = 1.35;
  run.modes_x = 6;
  EXPECT_EQ(io::describe_mismatch(run, table),
            "Mach number 1.2 in the table, 1.35 in the case; modes in x 12 in the table, 6 in the "
            "case");
  run = table;
  run.aspect_ratio = 1;
  run.modes_y = 3;
  run.edges = Edge::Clamped;
  EXPECT_EQ(io::describe_mismatch(run, table),
            "aspect ratio 0 in the table, 1 in the case; edges pinned in the table, clamped in "
            "the case; modes in y 1 in the table, 3 in the case");
}

TEST(AdmittanceCache, DirectoryFromOptionsAndEnvironment) {
  EnvVar a("TAIFUN_CACHE_DIR", "/tmp/tc"), b("XDG_CACHE_HOME", "/tmp/xdg"), c("HOME", "/tmp/home");
  io::CacheOptions o;
  EXPECT_EQ(io::cache_dir(o), "/tmp/tc");
  o.dir = "/explicit";
  EXPECT_EQ(io::cache_dir(o), "/explicit");
  o.dir.clear();
  ::setenv("TAIFUN_CACHE_DIR", "", 1);  // empty counts as unset
  EXPECT_EQ(io::cache_dir(o), "/tmp/xdg/taifun");
  ::setenv("XDG_CACHE_HOME", "relative", 1);  // XDG: only absolute paths count
  EXPECT_EQ(io::cache_dir(o), "/tmp/home/.cache/taifun");
  ::unsetenv("XDG_CACHE_HOME");
  EXPECT_EQ(io::cache_dir(o), "/tmp/home/.cache/taifun");
  ::unsetenv("HOME");
  EXPECT_THROW(io::cache_dir(o), Error);
}

TEST(AdmittanceCache, MissThenHitThenDamagedEntry) {
  TempDir tmp;
  EnvVar env("TAIFUN_CACHE_DIR", (tmp.dir / "cache" / "sub").c_str());  // created on demand
  const AdmittanceSpec sp = small_2d();
  const AccuracyOptions acc;
  const io::CacheOptions co;
  const std::string path = io::cache_path(sp, acc, co);
  EXPECT_EQ(
      path,
      (tmp.dir / "cache" / "sub" / ("admittance-" + io::cache_key(sp, acc) + ".h5")).string());

  std::string origin;
  const AdmittanceTable first = integrate::load_or_compute(sp, acc, co, &origin);
  EXPECT_EQ(origin, "computed");
  ASSERT_TRUE(fs::exists(path));
  // Nothing but the entry is left in the directory (no temporaries).
  int files = 0;
  for (const auto& e : fs::directory_iterator(fs::path(path).parent_path())) {
    ++files;
    EXPECT_EQ(e.path().string(), path);
  }
  EXPECT_EQ(files, 1);

  const auto mtime = fs::last_write_time(path);
  const AdmittanceTable second = integrate::load_or_compute(sp, acc, co, &origin);
  EXPECT_EQ(origin, "cache");
  expect_same(first, second);
  EXPECT_EQ(fs::last_write_time(path), mtime);  // not rewritten

  // Truncated entry: warned about, recomputed, replaced.
  fs::resize_file(path, fs::file_size(path) / 3);
  ::testing::internal::CaptureStderr();
  const AdmittanceTable third = integrate::load_or_compute(sp, acc, co, &origin);
  std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(origin, "computed");
  EXPECT_NE(err.find("warning: admittance cache: unusable entry: " + path), std::string::npos)
      << err;
  expect_same(first, third);
  integrate::load_or_compute(sp, acc, co, &origin);
  EXPECT_EQ(origin, "cache");

  // An entry holding another table (e.g. copied by hand): not used.
  const AdmittanceTable other = aero::compute_admittance(small_3d(), acc);
  write_file(path, other, acc);
  fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write);  // private, as written
  ::testing::internal::CaptureStderr();
  const AdmittanceTable fourth = integrate::load_or_compute(sp, acc, co, &origin);
  err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(origin, "computed");
  EXPECT_NE(err.find("holds the table of other parameters"), std::string::npos) << err;
  expect_same(first, fourth);

  // Flipped key in the entry: not used.
  {
    io::File f = io::File::open_rw(path);
    f.set_string_attr("cache_key", "0000000000000000");
  }
  ::testing::internal::CaptureStderr();
  integrate::load_or_compute(sp, acc, co, &origin);
  err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(origin, "computed");
  EXPECT_NE(err.find("cache_key 0000000000000000 does not match"), std::string::npos) << err;

  // A different accuracy is a different entry.
  AccuracyOptions finer = acc;
  finer.min_points = 30;
  integrate::load_or_compute(sp, finer, co, &origin);
  EXPECT_EQ(origin, "computed");
  EXPECT_NE(io::cache_path(sp, finer, co), path);
}

TEST(AdmittanceCache, DisabledComputesOnly) {
  TempDir tmp;
  io::CacheOptions co;
  co.enabled = false;
  co.dir = tmp / "never";
  std::string origin;
  const AdmittanceTable t = integrate::load_or_compute(small_2d(), {}, co, &origin);
  EXPECT_EQ(origin, "computed");
  EXPECT_EQ(t.spec.nsteps, 40);
  EXPECT_FALSE(fs::exists(co.dir));
}

TEST(AdmittanceCache, ConcurrentLookupsComputeOnce) {
  TempDir tmp;
  io::CacheOptions co;
  co.dir = tmp / "c";
  std::string o1, o2;
  AdmittanceTable t1, t2;
  std::thread a([&] { t1 = integrate::load_or_compute(small_3d(), {}, co, &o1); });
  std::thread b([&] { t2 = integrate::load_or_compute(small_3d(), {}, co, &o2); });
  a.join();
  b.join();
  EXPECT_TRUE((o1 == "computed" && o2 == "cache") || (o1 == "cache" && o2 == "computed"))
      << o1 << " " << o2;
  expect_same(t1, t2);
}

TEST(AdmittanceCache, UnusableDirectoryStillReturnsTheTable) {
  TempDir tmp;
  std::ofstream(tmp / "plain") << "a file, not a directory\n";
  io::CacheOptions co;
  co.dir = tmp / "plain/cache";  // cannot be created, even by root
  std::string origin;
  ::testing::internal::CaptureStderr();
  const AdmittanceTable t = integrate::load_or_compute(small_2d(), {}, co, &origin);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(origin, "computed");
  EXPECT_EQ(t.spec.nsteps, 40);
  EXPECT_NE(err.find("cannot create the cache directory"), std::string::npos) << err;
  EXPECT_NE(err.find("without being cached"), std::string::npos) << err;
}

}  // namespace
