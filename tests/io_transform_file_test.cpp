// The kernel-transform file (lib/io/transform_file.hpp) and the transform cache: the stored
// forms evaluate bit for bit as the built ones, damaged or inconsistent files are errors naming
// the file (and the dataset), the key follows every defining parameter, and the cache keeps the
// admittance cache's rules (misses, other-parameter entries, links, directory checks, failed
// stores). Interop (h5py, ncdump, the schema) is checked by hand and in tests/cli.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <complex>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include "aero/potential/admittance.hpp"
#include "aero/potential/compressed_transform.hpp"
#include "core/error.hpp"
#include "io/admittance_cache.hpp"
#include "io/admittance_file.hpp"
#include "h5/hdf5.hpp"
#include "io/transform_file.hpp"
#include "test_util.hpp"

namespace {

namespace fs = std::filesystem;
using namespace taifun;
using cd = std::complex<double>;
using taifun::test::TempDir;

constexpr int kPointsPerPiece = 96;  // KernelTransform's default

// 2-D pinned panel, 4 modes, M = 1.3 (s_max = 4.3): a fast transform with several pieces.
aero::AdmittanceSpec small_spec() {
  aero::AdmittanceSpec s;
  s.mach = 1.3;
  s.aspect_ratio = 0.0;
  s.edges = modes::Edge::Pinned;
  s.modes_x = 4;
  s.modes_y = 1;
  s.ds = 0.01;
  return s;
}

// The forms of small_spec(), built once for the whole suite.
const io::TransformForms& small_forms() {
  static const io::TransformForms forms = [] {
    const aero::AdmittanceKernels k(small_spec());
    const aero::KernelTransform kt(k, kPointsPerPiece);
    return io::TransformForms{kt.compressed().form(), kt.compressed_fine().form()};
  }();
  return forms;
}

void write_file(const std::string& path, const io::TransformForms& forms,
                const aero::AdmittanceSpec& spec = small_spec(),
                const aero::AccuracyOptions& acc = {}) {
  io::File f = io::File::create(path);
  io::write_transform(f, spec, acc, kPointsPerPiece, forms);
  f.close();
}

io::TransformForms read_file(const std::string& path, std::string* text = nullptr) {
  io::File f = io::File::open_read(path);
  return io::read_transform(f, text);
}

// The Error(Io) of reading `path` ("" when it reads).
std::string read_error(const std::string& path) {
  return test::io_error_of([&] { read_file(path); });
}

// The p where the p-method evaluates (growth, decay, high frequencies, both half-planes).
const cd kPoints[] = {cd(0.0, 0.0),   cd(0.3, 2.0),   cd(-0.5, 10.0), cd(1.0, 30.0),
                      cd(-2.0, 60.0), cd(0.5, -40.0), cd(0.05, 120.0)};

// Q^ and dQ^/dp of the two transforms are the same bits at every p of kPoints.
void expect_identical(const aero::CompressedTransform& a, const aero::CompressedTransform& b) {
  for (cd p : kPoints) {
    Eigen::MatrixXcd qa, dqa, qb, dqb;
    a.evaluate(p, qa, &dqa);
    b.evaluate(p, qb, &dqb);
    EXPECT_TRUE(qa == qb) << "Q^ at p = " << p;
    EXPECT_TRUE(dqa == dqb) << "dQ^/dp at p = " << p;
    EXPECT_EQ(a.error_bound(p), b.error_bound(p)) << "p = " << p;
  }
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Flips one bit of the stored bytes of `v` (which must occur once in the file): the damage
// of one value that HDF5 itself does not see.
void flip_stored_value(const std::string& path, double v) {
  std::string bytes = slurp(path);
  char pattern[sizeof v];
  std::memcpy(pattern, &v, sizeof v);
  const std::size_t at = bytes.find(std::string(pattern, sizeof v));
  ASSERT_NE(at, std::string::npos);
  ASSERT_EQ(bytes.find(std::string(pattern, sizeof v), at + 1), std::string::npos)
      << "the value is not unique in the file";
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(static_cast<std::streamoff>(at + 3));
  f.put(static_cast<char>(bytes[at + 3] ^ 0x10));
}

// A copy of a transform file without the object `skip` ("fine", "coarse/piece_half"), the
// attributes and values copied through the public API (no dimension scales: the reader needs
// none). The hand-made file of a program that forgot a variable.
void copy_without(const std::string& from, const std::string& to, const std::string& skip) {
  const io::File src = io::File::open_read(from);
  io::File dst = io::File::create(to);
  auto copy_attrs = [](const io::Object& a, const io::Object& b) {
    for (const std::string& name : a.attr_names()) {
      // The dimension-scale bookkeeping of HDF5 (references) is not copied.
      if (name == "DIMENSION_LIST" || name == "REFERENCE_LIST" || name == "CLASS" || name == "NAME")
        continue;
      try {
        b.set_string_attr(name, a.string_attr(name));
        continue;
      } catch (const Error&) {
      }
      try {
        b.set_int_attr(name, a.int_attr(name));
        continue;
      } catch (const Error&) {
      }
      b.set_double_attr(name, a.double_attr(name));
    }
  };
  copy_attrs(src, dst);
  for (const char* group : {"coarse", "fine"}) {
    if (skip == group) continue;
    const io::Group gs = src.open_group(group);
    const io::Group gd = dst.create_group(group);
    copy_attrs(gs, gd);
    for (const io::Member& m : gs.members()) {
      if (skip == std::string(group) + "/" + m.name) continue;
      const io::Dataset d = gs.open_dataset(m.name);
      io::Dataset c;
      try {
        c = gd.write_array(m.name, std::span<const std::int64_t>(d.read_ints()), d.dims(), "1",
                           "copy");
      } catch (const Error&) {
        c = gd.write_array(m.name, std::span<const double>(d.read_doubles()), d.dims(), "1",
                           "copy");
      }
      copy_attrs(d, c);
    }
  }
  dst.close();
}

}  // namespace

TEST(TransformFile, RoundTripEvaluatesBitIdentically) {
  TempDir tmp;
  const aero::AdmittanceKernels k(small_spec());
  const aero::KernelTransform kt(k, kPointsPerPiece);
  const io::TransformForms forms{kt.compressed().form(), kt.compressed_fine().form()};
  const std::string p = tmp / "t.h5";
  write_file(p, forms);
  std::string text;
  const io::TransformForms back = read_file(p, &text);
  EXPECT_EQ(text, io::transform_key_text(small_spec(), {}, kPointsPerPiece));
  expect_identical(aero::CompressedTransform(back.coarse), kt.compressed());
  expect_identical(aero::CompressedTransform(back.fine), kt.compressed_fine());
  EXPECT_EQ(back.coarse.tolerance, aero::kCoarseTolerance);
  EXPECT_EQ(back.fine.tolerance, aero::kFineTolerance);
  EXPECT_TRUE(back.fine.W == forms.fine.W && back.fine.US == forms.fine.US);
  EXPECT_TRUE(back.coarse.S == forms.coarse.S && back.coarse.D == forms.coarse.D);
  EXPECT_EQ(back.coarse.piece_degree, forms.coarse.piece_degree);
  // What a transform that adopts them checks (modes, memory length, pieces, S and D).
  const aero::KernelTransform fresh(k, kPointsPerPiece);
  EXPECT_EQ(fresh.adopt(std::make_unique<const aero::CompressedTransform>(back.coarse),
                        std::make_unique<const aero::CompressedTransform>(back.fine)),
            "");
  EXPECT_EQ(fresh.rules_built(), 0);
  expect_identical(fresh.compressed(), kt.compressed());

  // The layout: kind, version, key, a checksum on every dataset, row-major matrices.
  const io::File f = io::File::open_read(p);
  EXPECT_EQ(f.string_attr("taifun_file_kind"), "kernel-transform");
  EXPECT_EQ(f.int_attr("taifun_schema_version"), io::kTransformSchemaVersion);
  EXPECT_EQ(f.string_attr("cache_key"), io::transform_key(small_spec(), {}, kPointsPerPiece));
  for (const char* g : {"coarse", "fine"})
    for (const io::Member& m : f.open_group(g).members())
      EXPECT_EQ(f.open_group(g).open_dataset(m.name).string_attr("checksum").rfind("fnv1a64:", 0),
                0u)
          << g << "/" << m.name;
  const io::RowMatrix US = f.open_dataset("coarse/US").read_matrix();
  EXPECT_TRUE(US == forms.coarse.US);
}

TEST(TransformFile, FlippedValueIsAChecksumErrorNamingTheDataset) {
  TempDir tmp;
  const io::TransformForms& forms = small_forms();
  const std::string p = tmp / "t.h5";
  struct Case {
    const char* dataset;
    double value;
  };
  for (const Case& c :
       {Case{"coarse/US", forms.coarse.US(3, 1)}, Case{"fine/US", forms.fine.US(0, 2)},
        Case{"fine/W", forms.fine.W(1, 5)}, Case{"coarse/W", forms.coarse.W(2, 3)}}) {
    write_file(p, forms);
    flip_stored_value(p, c.value);
    const std::string msg = read_error(p);
    EXPECT_NE(msg.find(p + ":/" + c.dataset + ": values do not match the stored checksum"),
              std::string::npos)
        << msg;
  }
}

TEST(TransformFile, WrongKindMissingDataAndInconsistentSizesAreIoErrorsNamingTheFile) {
  TempDir tmp;
  const io::TransformForms& forms = small_forms();
  const std::string good = tmp / "good.h5", p = tmp / "t.h5";
  write_file(good, forms);
  ASSERT_EQ(read_error(good), "");

  auto edited = [&](const std::function<void(io::File&)>& edit) {
    fs::copy_file(good, p, fs::copy_options::overwrite_existing);
    io::File f = io::File::open_rw(p);
    edit(f);
    f.close();
    return read_error(p);
  };
  std::string msg =
      edited([](io::File& f) { f.set_string_attr("taifun_file_kind", "admittance"); });
  EXPECT_EQ(msg.rfind(p + ": not a TAIFUN kernel-transform file", 0), 0u) << msg;
  msg = edited([](io::File& f) { f.set_int_attr("taifun_schema_version", 2); });
  EXPECT_EQ(msg.rfind(p + ": kernel-transform schema version 2 is not supported", 0), 0u) << msg;
  msg = edited([](io::File& f) { f.set_string_attr("cache_key", "0000000000000000"); });
  EXPECT_EQ(msg.rfind(p + ": cache_key 0000000000000000 does not match cache_key_text", 0), 0u)
      << msg;
  msg = edited([](io::File& f) { f.set_int_attr("nx", 5); });
  EXPECT_EQ(msg.rfind(p + ": attribute nx = 5 but cache_key_text has nx=4", 0), 0u) << msg;
  msg = edited([](io::File& f) { f.open_group("fine").set_double_attr("tolerance", 1e-12); });
  EXPECT_NE(msg.find(p + ": group '/fine': tolerance 9.9999999999999998e-13 is not"),
            std::string::npos)
      << msg;
  msg = edited([](io::File& f) { f.open_group("coarse").set_int_attr("n_modes", 3); });
  EXPECT_EQ(msg.rfind(p + ": group '/coarse': n_modes = 3, but nx*ny = 4", 0), 0u) << msg;

  copy_without(good, p, "");  // the copy itself reads (so the cases below test what they say)
  EXPECT_EQ(read_error(p), "");
  copy_without(good, p, "coarse/piece_half");
  msg = read_error(p);
  EXPECT_EQ(msg, p + ": missing dataset '/coarse/piece_half'") << msg;
  copy_without(good, p, "fine");
  msg = read_error(p);
  EXPECT_EQ(msg, p + ": missing group '/fine'") << msg;

  // Sizes that contradict each other: the degrees do not add up to W's columns (caught by the
  // form's own check); US of another rank than W (caught by the dimensions).
  io::TransformForms bad = forms;
  bad.fine.piece_degree.back() += 1;
  write_file(p, bad);
  msg = read_error(p);
  EXPECT_EQ(msg.rfind(p + ": group '/fine': inconsistent compressed form: W must have", 0), 0u)
      << msg;
  bad = forms;
  bad.coarse.US.conservativeResize(Eigen::NoChange, bad.coarse.US.cols() - 1);
  EXPECT_THROW(write_file(p, bad), Error) << "the writer refuses it";
  bad = forms;
  bad.fine.tolerance = aero::kCoarseTolerance;  // not what the key text says
  EXPECT_THROW(write_file(p, bad), Error) << "the writer refuses it";

  // Not HDF5 at all, and truncated.
  std::ofstream(p) << "not a file\n";
  EXPECT_NE(read_error(p).find(p), std::string::npos);
  fs::copy_file(good, p, fs::copy_options::overwrite_existing);
  fs::resize_file(p, fs::file_size(p) / 2);
  EXPECT_NE(read_error(p).find(p), std::string::npos);
}

TEST(TransformFile, KeyFollowsEveryDefiningParameter) {
  const aero::AdmittanceSpec base = small_spec();
  const aero::AccuracyOptions acc;
  const std::string text = io::transform_key_text(base, acc, kPointsPerPiece);
  EXPECT_EQ(text.rfind("kind=kernel-transform\ncompression_algorithm_version=1\n"
                       "points_per_piece=96\ncoarse_tolerance=9.9999999999999994e-12\n"
                       "fine_tolerance=1e-13\n",
                       0),
            0u)
      << text;
  EXPECT_NE(text.find(io::cache_key_text(base, acc)), std::string::npos);
  EXPECT_EQ(io::transform_key(base, acc, kPointsPerPiece), io::fnv1a64_hex(text));
  EXPECT_NE(io::transform_key(base, acc, kPointsPerPiece), io::cache_key(base, acc));

  std::vector<std::string> keys{io::transform_key(base, acc, kPointsPerPiece)};
  auto spec_with = [&](const std::function<void(aero::AdmittanceSpec&)>& change) {
    aero::AdmittanceSpec s = base;
    change(s);
    keys.push_back(io::transform_key(s, acc, kPointsPerPiece));
  };
  auto acc_with = [&](const std::function<void(aero::AccuracyOptions&)>& change) {
    aero::AccuracyOptions a = acc;
    change(a);
    keys.push_back(io::transform_key(base, a, kPointsPerPiece));
  };
  spec_with([](aero::AdmittanceSpec& s) { s.mach = 1.35; });
  spec_with([](aero::AdmittanceSpec& s) { s.mach = std::nextafter(1.3, 2.0); });
  spec_with([](aero::AdmittanceSpec& s) {
    s.aspect_ratio = 1.0;
    s.modes_y = 1;
  });
  spec_with([](aero::AdmittanceSpec& s) {
    s.aspect_ratio = 2.0;
    s.modes_y = 1;
  });
  spec_with([](aero::AdmittanceSpec& s) {
    s.aspect_ratio = 1.0;
    s.modes_y = 2;
  });
  spec_with([](aero::AdmittanceSpec& s) { s.edges = modes::Edge::Clamped; });
  spec_with([](aero::AdmittanceSpec& s) { s.modes_x = 3; });
  keys.push_back(io::transform_key(base, acc, 128));
  acc_with([](aero::AccuracyOptions& a) { a.min_points += 1; });
  acc_with([](aero::AccuracyOptions& a) { a.points_per_radian *= 2; });
  acc_with([](aero::AccuracyOptions& a) { a.max_points += 1; });
  for (std::size_t i = 0; i < keys.size(); ++i)
    for (std::size_t j = i + 1; j < keys.size(); ++j)
      EXPECT_NE(keys[i], keys[j]) << "parameter sets " << i << " and " << j;

  // Not part of it: the threads (the values do not depend on them).
  aero::AccuracyOptions threads = acc;
  threads.threads = 7;
  EXPECT_EQ(io::transform_key(base, threads, kPointsPerPiece), keys.front());

  aero::AdmittanceSpec subsonic = base;
  subsonic.mach = 0.8;
  EXPECT_THROW(io::transform_key(subsonic, acc, kPointsPerPiece), Error);
  try {
    io::transform_key(base, acc, 1);
    ADD_FAILURE() << "points_per_piece = 1 accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    EXPECT_EQ(e.subject(), "points_per_piece");
  }
}

// ---- the transform cache -------------------------------------------------------------------

namespace {

io::CacheEntry entry_of(const io::CacheOptions& co, const aero::AdmittanceSpec& s = small_spec()) {
  return io::transform_cache_entry(s, {}, kPointsPerPiece, co);
}

bool store(const io::CacheEntry& e, const io::CacheOptions& co,
           const aero::AdmittanceSpec& s = small_spec()) {
  return io::transform_cache_store(e, s, {}, kPointsPerPiece, small_forms(), co);
}

}  // namespace

TEST(TransformCache, MissThenStoreThenHit) {
  TempDir tmp;
  io::CacheOptions co;
  co.dir = tmp / "cache/sub";  // created on demand
  const io::CacheEntry e = entry_of(co);
  ASSERT_TRUE(e.usable);
  EXPECT_EQ(e.path, tmp / ("cache/sub/transform-" +
                           io::transform_key(small_spec(), {}, kPointsPerPiece) + ".h5"));
  EXPECT_EQ(e.text, io::transform_key_text(small_spec(), {}, kPointsPerPiece));
  struct stat st {};
  ASSERT_EQ(::stat(co.dir.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0700u);

  ::testing::internal::CaptureStderr();
  EXPECT_FALSE(io::transform_cache_load(e, co));
  EXPECT_TRUE(store(e, co));
  const std::optional<io::TransformForms> hit = io::transform_cache_load(e, co);
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << "a miss and a hit warn of nothing";
  ASSERT_TRUE(hit);
  expect_identical(aero::CompressedTransform(hit->coarse),
                   aero::CompressedTransform(small_forms().coarse));
  expect_identical(aero::CompressedTransform(hit->fine),
                   aero::CompressedTransform(small_forms().fine));
  ASSERT_EQ(::stat(e.path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  int files = 0;  // no temporaries left
  for (const auto& d : fs::directory_iterator(co.dir)) {
    ++files;
    EXPECT_EQ(d.path().string(), e.path);
  }
  EXPECT_EQ(files, 1);
  // The provenance of the process that stored it.
  const io::File f = io::File::open_read(e.path);
  EXPECT_TRUE(f.has_attr("program") && f.has_attr("created") && f.has_attr("Conventions"));
  EXPECT_EQ(f.string_attr("title"), "TAIFUN kernel transform (compressed forms)");

  // Next to the admittance tables, under another name.
  EXPECT_NE(e.path, io::cache_path(small_spec(), {}, co));
}

TEST(TransformCache, EntryOfOtherParametersOrDamagedIsAMissWithAWarning) {
  TempDir tmp;
  io::CacheOptions co;
  co.dir = tmp / "cache";
  const io::CacheEntry e = entry_of(co);
  // A valid file of other parameters copied over the entry (its key text differs).
  aero::AdmittanceSpec other = small_spec();
  other.mach = 1.35;
  write_file(e.path, small_forms(), other);
  std::filesystem::permissions(e.path, std::filesystem::perms::owner_read |
                                           std::filesystem::perms::owner_write);
  ::testing::internal::CaptureStderr();
  EXPECT_FALSE(io::transform_cache_load(e, co));
  std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("warning: transform cache: unusable entry: " + e.path +
                     ": holds the transform of other parameters"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("rebuilding it"), std::string::npos) << err;

  // A damaged value: a miss, then replaced by a store.
  ASSERT_TRUE(store(e, co));
  flip_stored_value(e.path, small_forms().coarse.US(2, 0));
  ::testing::internal::CaptureStderr();
  EXPECT_FALSE(io::transform_cache_load(e, co));
  err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("transform cache: unusable entry: " + e.path +
                     ":/coarse/US: values do not match the stored checksum"),
            std::string::npos)
      << err;
  ASSERT_TRUE(store(e, co));
  EXPECT_TRUE(io::transform_cache_load(e, co));

  // Truncated.
  fs::resize_file(e.path, fs::file_size(e.path) / 3);
  ::testing::internal::CaptureStderr();
  EXPECT_FALSE(io::transform_cache_load(e, co));
  err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("transform cache: unusable entry: " + e.path), std::string::npos) << err;
}

TEST(TransformCache, SymlinkedEntryIsNeverFollowedAndIsReplaced) {
  TempDir tmp;
  io::CacheOptions co;
  co.dir = tmp / "cache";
  const io::CacheEntry e = entry_of(co);
  // A planted (valid!) entry behind a link: not served, not written through.
  const std::string planted = tmp / "planted.h5";
  write_file(planted, small_forms());
  ASSERT_EQ(read_error(planted), "");
  const std::string before = slurp(planted);
  fs::create_symlink(planted, e.path);
  ::testing::internal::CaptureStderr();
  EXPECT_FALSE(io::transform_cache_load(e, co));
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("transform cache: " + e.path +
                     " is a symbolic link, not a regular file; not used, rebuilding it"),
            std::string::npos)
      << err;
  ASSERT_TRUE(store(e, co));
  EXPECT_FALSE(fs::is_symlink(e.path));
  EXPECT_TRUE(fs::is_regular_file(e.path));
  struct stat st {};
  ASSERT_EQ(::stat(e.path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  EXPECT_EQ(slurp(planted), before);
  EXPECT_TRUE(io::transform_cache_load(e, co));
}

TEST(TransformCache, GroupOrWorldWritableDirectoryIsRefused) {
  TempDir tmp;
  io::CacheOptions co;
  co.dir = tmp / "cache";
  entry_of(co);
  for (const mode_t mode : {0777, 0720, 0702}) {
    ::chmod(co.dir.c_str(), mode);
    try {
      entry_of(co);
      ADD_FAILURE() << "a cache directory of mode " << mode << " was used";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Io);
      EXPECT_EQ(e.subject(), co.dir);
      EXPECT_NE(std::string(e.what()).find("refusing the cache directory: group- or "
                                           "world-writable"),
                std::string::npos)
          << e.what();
    }
  }
  ::chmod(co.dir.c_str(), 0755);  // readable by others is fine (as ssh)
  EXPECT_TRUE(entry_of(co).usable);
}

TEST(TransformCache, FailedStoreIsAWarning) {
  TempDir tmp;
  io::CacheOptions co;
  co.dir = tmp / "cache";
  const io::CacheEntry e = entry_of(co);
  ASSERT_TRUE(e.usable);
  if (::geteuid() != 0) {  // root writes into a read-only directory
    ::chmod(co.dir.c_str(), 0500);
    ::testing::internal::CaptureStderr();
    EXPECT_FALSE(store(e, co));
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_NE(err.find("warning: transform cache: "), std::string::npos) << err;
    EXPECT_NE(err.find("; the transform is used without being cached"), std::string::npos) << err;
    ::chmod(co.dir.c_str(), 0700);
  }
  // The directory gone between the lookup and the store (fails for root too).
  fs::remove_all(co.dir);
  ::testing::internal::CaptureStderr();
  EXPECT_FALSE(store(e, co));
  std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("warning: transform cache: "), std::string::npos) << err;
  EXPECT_NE(err.find("; the transform is used without being cached"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(e.path));

  // A directory that cannot be created: an unusable entry with a warning, nothing stored.
  std::ofstream(tmp / "plain") << "a file, not a directory\n";
  co.dir = tmp / "plain/cache";
  ::testing::internal::CaptureStderr();
  const io::CacheEntry u = entry_of(co);
  err = ::testing::internal::GetCapturedStderr();
  EXPECT_FALSE(u.usable);
  EXPECT_NE(err.find("transform cache: "), std::string::npos) << err;
  EXPECT_NE(err.find("cannot create the cache directory"), std::string::npos) << err;
  EXPECT_FALSE(io::transform_cache_load(u, co));
}
