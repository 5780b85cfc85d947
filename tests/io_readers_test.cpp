// The HDF5 readers against hostile and damaged files: every dimension of every
// dataset of every file kind is checked against its dimensions before anything is indexed;
// admittance tables carry checksums of their values (a damaged cache entry is recomputed, a
// damaged table file is an error); a history that diverged to NaN is analysed up to the
// divergence.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "aero/potential/admittance.hpp"
#include "analysis/analysis.hpp"
#include "core/error.hpp"
#include "cache/policy.hpp"
#include "io/admittance_cache.hpp"
#include "io/admittance_file.hpp"
#include "h5/hdf5.hpp"
#include "io/history_reader.hpp"
#include "io/detail/layout_check.hpp"
#include "h5/output.hpp"
#include "test_util.hpp"

using namespace taifun;
namespace fs = std::filesystem;
using taifun::test::TempDir;

namespace {

// Sizes of the dimensions of the well-formed test files.
const std::map<std::string, std::uint64_t> kSize = {
    {"time", 5},     {"mode", 2},     {"x", 3},         {"y", 4},  {"s", 6},
    {"mode_col", 2}, {"extremum", 7}, {"amplitude", 3}, {"run", 4}};

// Writes every variable of `layout` with the sizes of kSize, except `odd`, whose dimension
// `odd_dim` is one longer (or, with odd_dim = -1, which has one dimension too many).
void write_layout(const io::Group& g, std::span<const io::VariableDims> layout,
                  const std::string& odd = "", int odd_dim = 0) {
  for (const io::VariableDims& v : layout) {
    io::Dims d;
    for (const char* n : v.dims) d.push_back(kSize.at(n));
    if (v.name == odd) {
      if (odd_dim < 0)
        d.push_back(2);
      else
        d[static_cast<std::size_t>(odd_dim)] += 1;
    }
    std::uint64_t n = 1;
    for (std::uint64_t e : d) n *= e;
    std::vector<double> values(n);
    for (std::uint64_t i = 0; i < n; ++i) values[i] = static_cast<double>(i);
    g.write_array(v.name, std::span<const double>(values), d, "1", "test");
  }
}

std::string check_error(const std::string& path, const std::string& kind,
                        std::span<const io::VariableDims> layout, const std::string& odd,
                        int odd_dim) {
  {
    io::File f = io::File::create(path);
    f.set_string_attr("taifun_file_kind", kind);
    write_layout(f, layout, odd, odd_dim);
  }
  io::File f = io::File::open_read(path);
  try {
    io::check_file_dimensions(f);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Io) << e.what();
    return e.what();
  }
  return "";
}

struct Kind {
  const char* name;
  std::span<const io::VariableDims> layout;
};

std::vector<Kind> kinds() {
  return {{"history", io::history_layout()},
          {"surface", io::surface_layout()},
          {"analysis", io::analysis_layout()},
          {"study", io::study_layout()},
          {"admittance", io::admittance_layout()}};
}

}  // namespace

TEST(Readers, WellFormedFilesOfEveryKindPass) {
  TempDir tmp;
  for (const Kind& k : kinds()) {
    const std::string p = tmp / (std::string(k.name) + ".h5");
    EXPECT_EQ(check_error(p, k.name, k.layout, "", 0), "") << k.name;
  }
}

TEST(Readers, EveryDimensionOfEveryDatasetIsChecked) {
  TempDir tmp;
  int cases = 0;
  for (const Kind& k : kinds())
    for (const io::VariableDims& v : k.layout)
      for (int dim = -1; dim < static_cast<int>(v.dims.size()); ++dim) {
        const std::string p =
            tmp / (std::string(k.name) + "_" + v.name + "_" + std::to_string(dim + 1) + ".h5");
        const std::string msg = check_error(p, k.name, k.layout, v.name, dim);
        ++cases;
        ASSERT_FALSE(msg.empty()) << k.name << ": " << v.name << " dim " << dim
                                  << " with a wrong extent was accepted";
        EXPECT_NE(msg.find("shape ["), std::string::npos) << msg;
        EXPECT_NE(msg.find("does not match"), std::string::npos) << msg;
        // A non-coordinate variable of the wrong shape is named itself; a coordinate of the
        // wrong length shows up at the first variable using it.
        const bool coordinate = v.dims.size() == 1 && v.name == std::string(v.dims[0]);
        if (!coordinate || dim < 0) {
          EXPECT_NE(msg.find(p + ":/" + v.name + ": shape"), std::string::npos) << msg;
        }
      }
  EXPECT_GT(cases, 60);
}

TEST(Readers, HistoryWithFewerColumnsOfWThanPointsIsRefused) {
  // The reproduction: w of [101, 1] with 3 points in x was analysed from garbage memory.
  TempDir tmp;
  const std::string p = tmp / "h.h5";
  {
    io::File f = io::File::create(p);
    f.set_string_attr("taifun_file_kind", "history");
    std::vector<double> t(101), x = {0.25, 0.5, 0.75}, w(101);
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = 0.01 * static_cast<double>(i);
    f.write_vector("time", std::span<const double>(t), "1", "tau");
    f.write_vector("x", std::span<const double>(x), "1", "xi");
    f.write_array("w", std::span<const double>(w), {101, 1}, "1", "w/h");
  }
  io::File f = io::File::open_read(p);
  try {
    io::read_history(f);
    ADD_FAILURE() << "a history with w of [101, 1] and 3 points was read";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Io);
    EXPECT_EQ(std::string(e.what()), p + ":/w: shape [101, 1] does not match x [3]");
  }
}

// ---- checksums of the admittance table -------------------------------------------------------

namespace {

aero::AdmittanceSpec small_table() {
  aero::AdmittanceSpec s;
  s.mach = 2.0;
  s.aspect_ratio = 0.0;
  s.modes_x = 3;
  s.modes_y = 1;
  s.ds = 0.05;
  return s;
}

void write_table(const std::string& path, const aero::AdmittanceTable& t) {
  io::AtomicOutput out(path);
  const char* argv[] = {"io_readers_test", nullptr};
  io::write_provenance(out.file(), "io_readers_test", 1, argv, "TAIFUN admittance test");
  io::write_admittance(out.file(), t, {});
  out.commit();
}

std::string read_table_error(const std::string& path) {
  try {
    io::File f = io::File::open_read(path);
    io::read_admittance(f);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Io) << e.what();
    return e.what();
  }
  return "";
}

// Flips one bit of the stored value `v` (located by its bytes in the file, contiguous layout).
void flip_stored_value(const std::string& path, double v) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  char pattern[sizeof v];
  std::memcpy(pattern, &v, sizeof v);
  const std::size_t at = bytes.find(std::string(pattern, sizeof v));
  ASSERT_NE(at, std::string::npos);
  ASSERT_EQ(bytes.find(std::string(pattern, sizeof v), at + 1), std::string::npos)
      << "the value is not unique in the file";
  f.seekp(static_cast<std::streamoff>(at + 3));
  f.put(static_cast<char>(bytes[at + 3] ^ 0x10));
}

}  // namespace

TEST(AdmittanceChecksum, StoredAndVerified) {
  TempDir tmp;
  const aero::AdmittanceTable t = aero::compute_admittance(small_table(), {});
  const std::string p = tmp / "t.h5";
  write_table(p, t);
  io::File f = io::File::open_read(p);
  EXPECT_EQ(f.int_attr("taifun_schema_version"), 2);
  for (const char* name : {"s", "H", "I", "S", "D"})
    EXPECT_EQ(f.open_dataset(name).string_attr("checksum").rfind("fnv1a64:", 0), 0u) << name;
  EXPECT_EQ(f.open_dataset("H").string_attr("checksum"), io::values_checksum(t.H));
  io::AdmittanceFileInfo info;
  io::read_admittance(f, &info);
  EXPECT_TRUE(info.checksummed);
  // The checksum sees any one-byte change and is independent of the value's position only
  // through the order.
  std::vector<double> v = {1.0, 2.0, 3.0};
  const std::string c = io::values_checksum(v);
  v[1] = std::nextafter(2.0, 3.0);
  EXPECT_NE(io::values_checksum(v), c);
  EXPECT_NE(io::values_checksum(std::vector<double>{2.0, 1.0, 3.0}),
            io::values_checksum(std::vector<double>{1.0, 2.0, 3.0}));
}

TEST(AdmittanceChecksum, FlippedByteInHOrSIsAnErrorNamingTheDataset) {
  TempDir tmp;
  const aero::AdmittanceTable t = aero::compute_admittance(small_table(), {});
  const std::string good = tmp / "good.h5";
  write_table(good, t);
  ASSERT_EQ(read_table_error(good), "");
  // One value of H (inside the memory, row 3) and one of S.
  const std::size_t n = 3;
  const double h = t.H[3 * n * n + 1];
  const double s = t.S(0, 1);
  for (const auto& [name, value] : {std::pair{"H", h}, std::pair{"S", s}}) {
    const std::string p = tmp / (std::string(name) + ".h5");
    fs::copy_file(good, p);
    flip_stored_value(p, value);
    const std::string msg = read_table_error(p);
    EXPECT_NE(msg.find(p + ":/" + name + ": values do not match the stored checksum"),
              std::string::npos)
        << msg;
  }
}

TEST(AdmittanceChecksum, ValueScaledBy1000WithTheOldChecksumIsAnError) {
  // A consistent rewrite of one value (what h5py does: HDF5's own Fletcher32 would be
  // recomputed) is caught because the checksum is of the values.
  TempDir tmp;
  const aero::AdmittanceTable t = aero::compute_admittance(small_table(), {});
  const std::string good = tmp / "good.h5", p = tmp / "scaled.h5";
  write_table(good, t);
  aero::AdmittanceTable edited = t;
  edited.H[40] *= 1000;
  write_table(p, edited);
  {
    io::File f = io::File::open_rw(p);
    io::File g = io::File::open_read(good);
    f.open_dataset("H").set_string_attr("checksum", g.open_dataset("H").string_attr("checksum"));
  }
  EXPECT_NE(read_table_error(p).find(":/H: values do not match the stored checksum"),
            std::string::npos);
}

TEST(AdmittanceChecksum, LegacyFileIsReadUnverified) {
  TempDir tmp;
  const aero::AdmittanceTable t = aero::compute_admittance(small_table(), {});
  const std::string p = tmp / "v1.h5";
  write_table(p, t);
  {
    io::File f = io::File::open_rw(p);
    f.set_int_attr("taifun_schema_version", 1);
  }
  io::File f = io::File::open_read(p);
  io::AdmittanceFileInfo info;
  io::read_admittance(f, &info);
  EXPECT_FALSE(info.checksummed);
}

TEST(AdmittanceChecksum, DamagedOrLegacyCacheEntryIsRecomputedWithAWarning) {
  TempDir tmp;
  io::CacheOptions o;
  o.dir = tmp / "cache";
  const aero::AdmittanceSpec spec = small_table();
  std::string origin;
  const aero::AdmittanceTable t = integrate::load_or_compute(spec, {}, o, &origin);
  ASSERT_EQ(origin, "computed");
  const std::string entry = io::cache_path(spec, {}, o);
  // One flipped byte inside H: recomputed with a warning, and the entry replaced.
  flip_stored_value(entry, t.H[2 * 9 + 4]);
  ::testing::internal::CaptureStderr();
  const aero::AdmittanceTable r = integrate::load_or_compute(spec, {}, o, &origin);
  std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(origin, "computed");
  EXPECT_NE(err.find("warning: admittance cache: unusable entry"), std::string::npos) << err;
  EXPECT_NE(err.find(":/H: values do not match the stored checksum"), std::string::npos) << err;
  EXPECT_EQ(r.H, t.H);
  integrate::load_or_compute(spec, {}, o, &origin);
  EXPECT_EQ(origin, "cache");
  // An entry written before checksums: recomputed too.
  {
    io::File f = io::File::open_rw(entry);
    f.set_int_attr("taifun_schema_version", 1);
  }
  ::testing::internal::CaptureStderr();
  integrate::load_or_compute(spec, {}, o, &origin);
  err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(origin, "computed");
  EXPECT_NE(err.find("without checksums"), std::string::npos) << err;
  integrate::load_or_compute(spec, {}, o, &origin);
  EXPECT_EQ(origin, "cache");
}

// ---- histories that diverged to NaN ----------------------------------------------------------

TEST(AnalyzeFinite, AnalysesThePartBeforeTheDivergence) {
  std::vector<double> tau, w;
  for (int i = 0; i < 4000; ++i) {
    tau.push_back(0.01 * i);
    w.push_back(std::exp(0.05 * tau.back()) * std::sin(2 * M_PI * tau.back()));
  }
  analysis::Options o;
  o.skip_until_tau = 0;
  o.start_analyse_at_tau = 0;
  const analysis::Result finite = analysis::analyze(tau, w, o);
  EXPECT_FALSE(finite.diverged);
  std::vector<double> tau2 = tau, w2 = w;
  tau2.push_back(40.0);
  w2.push_back(std::numeric_limits<double>::quiet_NaN());
  tau2.push_back(40.01);
  w2.push_back(std::numeric_limits<double>::infinity());
  EXPECT_THROW(analysis::analyze(tau2, w2, o), Error);
  const analysis::Result r = analysis::analyze_finite(tau2, w2, o);
  EXPECT_TRUE(r.diverged);
  EXPECT_EQ(r.diverged_at_tau, 40.0);
  EXPECT_EQ(r.classification, finite.classification);
  EXPECT_EQ(r.extrema.size(), finite.extrema.size());
  EXPECT_NE(r.reason.find("diverged"), std::string::npos) << r.reason;
}
