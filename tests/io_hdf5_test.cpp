// taifun::io HDF5 layer: round trips of every type, appendable series surviving an early stop,
// in-memory images, and error messages that name the file and the object.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "h5/hdf5.hpp"
#include "test_util.hpp"

namespace {

namespace fs = std::filesystem;
using taifun::Error;
using taifun::ErrorKind;
using namespace taifun::io;

// A fresh directory per test, removed at the end.
using taifun::test::TempDir;

// The message of the taifun::Error thrown by f (kind checked), or "" if none is thrown.
template <class F>
std::string error_of(F&& f, ErrorKind kind = ErrorKind::Io) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(static_cast<int>(e.kind()), static_cast<int>(kind)) << e.what();
    return e.what();
  }
  return "";
}

Bytes read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void write_bytes(const std::string& path, const Bytes& b) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

const std::string kUtf8 = "Spannung \xcf\x83 / Pa \xe2\x80\x94 \xc3\xbc";  // σ, em dash, ü

// Writes one of everything into `g`.
void write_everything(const Group& g) {
  g.set_string_attr("title_ascii", "panel flutter");
  g.set_string_attr("title_utf8", kUtf8);
  g.set_string_attr("empty", "");
  g.set_double_attr("mach", 1.75);
  g.set_int_attr("modes", -9007199254740993LL);  // not representable as double
  const std::vector<double> dv{0.5, -1.25, 1e-300};
  const std::vector<std::int64_t> iv{1, -2, 4611686018427387904LL};
  g.set_doubles_attr("dv", dv);
  g.set_ints_attr("iv", iv);

  const std::vector<double> x{0.0, 0.25, 0.5, 0.75, 1.0};
  g.write_vector("x", x, "m", "chordwise position");
  const std::vector<std::int64_t> n{3, 1, 4, 1, 5, 9};
  g.write_vector("n64", n, "1", "int64 data");
  const std::vector<std::int32_t> n32{-7, 8};
  g.write_vector("n32", n32, "1", "int32 data");
  g.write_vector("empty", std::span<const double>(), "1", "zero-length");

  RowMatrix r(2, 3);
  r << 1, 2, 3, 4, 5, 6;
  g.write_matrix("row_major", r, "Pa", "row-major matrix");
  Eigen::MatrixXd c(3, 2);  // column-major: converted at the boundary, not reinterpreted
  c << 1, 2, 3, 4, 5, 6;
  g.write_matrix("col_major", c, "Pa", "column-major matrix");
  Eigen::MatrixXd big = Eigen::MatrixXd::NullaryExpr(
      5, 6, [](Eigen::Index i, Eigen::Index j) { return 10.0 * double(i) + double(j); });
  g.write_matrix("block", big.block(1, 2, 3, 2), "1", "strided block");

  std::vector<double> a(2 * 3 * 4);
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = double(i) + 0.5;
  g.write_array("cube", a, {2, 3, 4}, "m s-1", "3-D array");
}

void check_everything(const Group& g) {
  EXPECT_EQ(g.string_attr("title_ascii"), "panel flutter");
  EXPECT_EQ(g.string_attr("title_utf8"), kUtf8);
  EXPECT_EQ(g.string_attr("empty"), "");
  EXPECT_EQ(g.double_attr("mach"), 1.75);
  EXPECT_EQ(g.int_attr("modes"), -9007199254740993LL);
  EXPECT_EQ(g.doubles_attr("dv"), (std::vector<double>{0.5, -1.25, 1e-300}));
  EXPECT_EQ(g.ints_attr("iv"), (std::vector<std::int64_t>{1, -2, 4611686018427387904LL}));
  EXPECT_EQ(g.double_attr("modes"), -9007199254740992.0);  // integer read as double

  Dataset x = g.open_dataset("x");
  EXPECT_EQ(x.dims(), (Dims{5}));
  EXPECT_EQ(x.read_doubles(), (std::vector<double>{0.0, 0.25, 0.5, 0.75, 1.0}));
  EXPECT_EQ(x.string_attr("units"), "m");
  EXPECT_EQ(x.string_attr("long_name"), "chordwise position");
  EXPECT_EQ(g.open_dataset("n64").read_ints(), (std::vector<std::int64_t>{3, 1, 4, 1, 5, 9}));
  EXPECT_EQ(g.open_dataset("n32").read_ints(), (std::vector<std::int64_t>{-7, 8}));
  EXPECT_EQ(g.open_dataset("n32").read_doubles(), (std::vector<double>{-7, 8}));
  EXPECT_EQ(g.open_dataset("empty").dims(), (Dims{0}));
  EXPECT_TRUE(g.open_dataset("empty").read_doubles().empty());

  Dataset rm = g.open_dataset("row_major");
  EXPECT_EQ(rm.dims(), (Dims{2, 3}));
  EXPECT_EQ(rm.read_doubles(), (std::vector<double>{1, 2, 3, 4, 5, 6}));  // C order on disk
  RowMatrix r = rm.read_matrix();
  ASSERT_EQ(r.rows(), 2);
  ASSERT_EQ(r.cols(), 3);
  EXPECT_EQ(r(1, 0), 4.0);
  EXPECT_EQ(r(0, 2), 3.0);

  Dataset cm = g.open_dataset("col_major");
  EXPECT_EQ(cm.dims(), (Dims{3, 2}));
  EXPECT_EQ(cm.read_doubles(), (std::vector<double>{1, 2, 3, 4, 5, 6}));
  RowMatrix c = cm.read_matrix();
  EXPECT_EQ(c(2, 1), 6.0);
  EXPECT_EQ(c(1, 0), 3.0);

  Dataset b = g.open_dataset("block");
  EXPECT_EQ(b.dims(), (Dims{3, 2}));
  EXPECT_EQ(b.read_doubles(), (std::vector<double>{12, 13, 22, 23, 32, 33}));

  Dataset cube = g.open_dataset("cube");
  EXPECT_EQ(cube.dims(), (Dims{2, 3, 4}));
  std::vector<double> a = cube.read_doubles();
  ASSERT_EQ(a.size(), 24u);
  EXPECT_EQ(a[1 * 12 + 2 * 4 + 3], 23.5);  // element [1][2][3]
  EXPECT_EQ(cube.string_attr("units"), "m s-1");
}

TEST(IoHdf5, RoundTripOfEveryType) {
  TempDir tmp;
  const std::string path = tmp / "all.h5";
  std::string text;
  for (int i = 0; i < 5000; ++i) text += "line " + std::to_string(i) + " \xce\xb1=1\n";
  ASSERT_GT(text.size(), kMaxAttributeBytes);  // far beyond what an attribute may hold
  {
    File f = File::create(path);
    write_everything(f);
    {
      Group sub = f.create_group("results");
      write_everything(sub);
      Group deep = sub.create_group("deeper");
      deep.write_text("input", text, "raw input file");
      deep.write_text("empty_text", "", "empty text");
    }
    f.set_string_attr("mach_note", "first");
    f.set_string_attr("mach_note", "replaced");  // attributes are replaced, not duplicated
    f.close();
  }
  File f = File::open_read(path);
  check_everything(f);
  check_everything(f.open_group("results"));
  EXPECT_EQ(f.string_attr("mach_note"), "replaced");
  EXPECT_TRUE(f.exists("results/deeper/input"));
  EXPECT_TRUE(f.exists("/results/deeper"));
  EXPECT_FALSE(f.exists("results/nothing/input"));
  EXPECT_FALSE(f.exists("nothing"));
  Dataset in = f.open_group("results").open_group("deeper").open_dataset("input");
  EXPECT_EQ(in.read_text(), text);
  EXPECT_EQ(in.string_attr("long_name"), "raw input file");
  EXPECT_FALSE(in.has_attr("units"));
  EXPECT_EQ(f.open_dataset("results/deeper/empty_text").read_text(), "");

  // Members in creation order, with kinds.
  std::vector<Member> m = f.members();
  std::vector<std::string> names;
  for (const auto& e : m) names.push_back(e.name);
  EXPECT_EQ(names, (std::vector<std::string>{"x", "n64", "n32", "empty", "row_major", "col_major",
                                             "block", "cube", "results"}));
  EXPECT_EQ(m.back().kind, MemberKind::Group);
  EXPECT_EQ(m.front().kind, MemberKind::Dataset);
  std::vector<std::string> an = f.open_dataset("x").attr_names();
  EXPECT_EQ(an, (std::vector<std::string>{"long_name", "units"}));
}

TEST(IoHdf5, ReadTypeMismatchesAreErrors) {
  TempDir tmp;
  const std::string path = tmp / "t.h5";
  {
    File f = File::create(path);
    f.set_string_attr("s", "text");
    f.set_double_attr("d", 2.5);
    f.write_text("doc", "{}", "JSON");
    f.write_vector("v", std::vector<double>{1, 2}, "1", "v");
  }
  File f = File::open_read(path);
  EXPECT_EQ(error_of([&] { f.double_attr("s"); }), path + ":/: attribute 's': not numeric");
  EXPECT_EQ(error_of([&] { f.int_attr("d"); }), path + ":/: attribute 'd': not an integer");
  EXPECT_EQ(error_of([&] { f.string_attr("nope"); }), path + ":/: no attribute 'nope'");
  EXPECT_EQ(error_of([&] { f.open_dataset("doc").read_doubles(); }),
            path + ":/doc: dataset is not numeric");
  EXPECT_EQ(error_of([&] { f.open_dataset("v").read_matrix(); }),
            path + ":/v: expected a 2-D dataset, found dims [2]");
  EXPECT_EQ(error_of([&] { f.open_dataset("missing"); }), path + ":/missing: no such dataset");
  EXPECT_EQ(error_of([&] { f.open_group("g"); }), path + ":/g: no such group");
}

TEST(IoHdf5, ErrorMessagesNameFileAndObject) {
  TempDir tmp;
  const std::string path = tmp / "out.h5";
  File f = File::create(path, "out.h5");
  f.write_vector("q", std::vector<double>{1.0}, "m", "q");
  EXPECT_EQ(error_of([&] { f.write_vector("q", std::vector<double>{2.0}, "m", "q"); }),
            "out.h5:/q: cannot create dataset (name already exists)");
  Group g = f.create_group("g");
  EXPECT_EQ(error_of([&] { f.create_group("g"); }),
            "out.h5:/g: cannot create group (name already exists)");
  EXPECT_EQ(error_of(
                [&] {
                  g.write_matrix("m", RowMatrix(2, 2), "1", "m");
                  g.open_dataset("m").attach_scale(g.open_dataset("m"), 0);
                },
                ErrorKind::Internal),
            "out.h5:/g/m: attach_scale: /g/m is not a dimension scale (call make_scale)");
  std::string big(kMaxAttributeBytes + 1, 'a');
  EXPECT_NE(error_of([&] { f.set_string_attr("big", big); }, ErrorKind::Internal)
                .find("attributes must stay below 64 KiB"),
            std::string::npos);
  EXPECT_EQ(error_of(
                [&] {
                  f.write_array("a", std::vector<double>(5), {2, 3}, "1", "a");
                },
                ErrorKind::Internal),
            "out.h5:/a: write_array: 5 values do not fill dims [2, 3]");
}

TEST(IoHdf5, OpeningMissingTruncatedOrForeignFilesNamesTheFile) {
  TempDir tmp;
  const std::string missing = tmp / "missing.h5";
  EXPECT_EQ(error_of([&] { File::open_read(missing); }),
            missing + ": cannot open (No such file or directory)");
  EXPECT_EQ(error_of([&] { File::create(tmp / "no/such/dir/x.h5"); }),
            tmp / "no/such/dir/x.h5" + ": cannot create file (No such file or directory)");

  const std::string good = tmp / "good.h5";
  {
    File f = File::create(good);
    f.write_vector("x", std::vector<double>(1000, 1.0), "1", "x");
  }
  Bytes b = read_bytes(good);
  ASSERT_GT(b.size(), 8000u);
  const std::string half = tmp / "half.h5";
  write_bytes(half, Bytes(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(b.size() / 2)));
  EXPECT_EQ(error_of([&] { File::open_read(half); }), half + ": not an HDF5 file or truncated");

  const std::string text = tmp / "case.inp";
  std::ofstream(text) << "mach = 2.0\n";
  EXPECT_EQ(error_of([&] { File::open_read(text); }), text + ": not an HDF5 file or truncated");
  EXPECT_EQ(error_of([&] { File::open_read(tmp.dir.string()); }),
            tmp.dir.string() + ": cannot open (Is a directory)");

  EXPECT_EQ(error_of([&] { File::open_image(Bytes(b.begin(), b.begin() + 3000), "img"); }),
            "img: not an HDF5 file or truncated");
  EXPECT_EQ(error_of([&] { File::open_image(Bytes{}, "img"); }),
            "img: not an HDF5 file or truncated");
}

TEST(IoHdf5, AppendableKeepsEveryRowWhenDestroyedWithoutClose) {
  TempDir tmp;
  const std::string path = tmp / "hist.h5";
  {
    File f = File::create(path);
    AppendOptions o;
    o.flush_rows = 4;
    AppendableDataset t = f.create_appendable("time", {}, "s", "time", o);
    AppendableDataset q = f.create_appendable("q", {3}, "m", "modal amplitudes", o);
    for (int i = 0; i < 10; ++i) {
      t.append(0.1 * i);
      const double row[3] = {double(i), -double(i), 0.5 * i};
      q.append_row(row, 3);
    }
    EXPECT_EQ(q.rows(), 10u);
    // No close(): the objects go out of scope as they would when an exception unwinds.
  }
  File f = File::open_read(path);
  Dataset q = f.open_dataset("q");
  EXPECT_EQ(q.dims(), (Dims{10, 3}));
  RowMatrix m = q.read_matrix();
  EXPECT_EQ(m(9, 0), 9.0);
  EXPECT_EQ(m(9, 1), -9.0);
  EXPECT_EQ(m(7, 2), 3.5);
  std::vector<double> t = f.open_dataset("time").read_doubles();
  ASSERT_EQ(t.size(), 10u);
  EXPECT_DOUBLE_EQ(t[9], 0.9);
  EXPECT_EQ(q.string_attr("units"), "m");
  EXPECT_EQ(q.read_rows(8, 2), (std::vector<double>{8, -8, 4, 9, -9, 4.5}));
  EXPECT_TRUE(q.read_rows(10, 0).empty());
  EXPECT_EQ(error_of([&] { q.read_rows(9, 2); }),
            path + ":/q: rows [9, 11) outside the 10 rows of the dataset");
}

TEST(IoHdf5, AppendableFileIsReadableWhileTheRunIsStillGoing) {
  // A killed run never reaches any destructor: what was flushed (every K rows) must already
  // form a consistent file. Copy the file while it is open and read the copy.
  TempDir tmp;
  const std::string path = tmp / "live.h5";
  File f = File::create(path);
  AppendOptions o;
  o.flush_rows = 4;
  o.deflate = 4;
  o.shuffle = true;
  o.chunk_rows = 3;
  AppendableDataset q = f.create_appendable("q", {2}, "m", "q", o);
  std::vector<double> rows;
  for (int i = 0; i < 9; ++i) {
    rows.push_back(i);
    rows.push_back(100 + i);
  }
  q.append_rows(rows.data(), 9);  // 9 rows: flushed at once (>= K)
  const double extra[2] = {-1, -2};
  q.append_row(extra, 2);  // buffered only
  EXPECT_EQ(q.rows(), 10u);
  const std::string copy = tmp / "copy.h5";
  fs::copy_file(path, copy);
  {
    File c = File::open_read(copy);
    Dataset d = c.open_dataset("q");
    EXPECT_EQ(d.dims(), (Dims{9, 2}));
    std::vector<double> v = d.read_doubles();
    EXPECT_EQ(v, std::vector<double>(rows.begin(), rows.end()));
  }
  EXPECT_EQ(error_of([&] { q.append_row(extra, 3); }, ErrorKind::Internal),
            path + ":/q: append_row: got 3 values, a row holds 2");
  q.close();
  EXPECT_EQ(error_of([&] { q.append_row(extra, 2); }, ErrorKind::Internal),
            path + ":/q: append to a closed dataset");
  EXPECT_EQ(f.open_dataset("q").dims(), (Dims{10, 2}));
}

TEST(IoHdf5, DimensionScales) {
  TempDir tmp;
  const std::string path = tmp / "scales.h5";
  {
    File f = File::create(path);
    AppendableDataset t = f.create_appendable("time", {}, "s", "time");
    t.dataset().make_scale("time");
    Dataset mode = f.create_index_scale("mode", 3, "mode index");
    AppendableDataset q = f.create_appendable("q", {3}, "m", "q");
    q.dataset().attach_scale(t.dataset(), 0);
    q.dataset().attach_scale(mode, 1);
    for (int i = 0; i < 5; ++i) {
      t.append(i * 0.5);
      const double r[3] = {1, 2, 3};
      q.append_row(r, 3);
    }
    EXPECT_TRUE(mode.is_scale());
    EXPECT_FALSE(q.dataset().is_scale());
    Dataset bad = f.write_vector("four", std::vector<double>(4), "1", "four");
    EXPECT_EQ(
        error_of(
            [&] { f.write_matrix("m", RowMatrix::Zero(4, 2), "1", "m").attach_scale(mode, 1); },
            ErrorKind::Internal),
        path + ":/m: attach_scale: dimension 1 has length 2 but scale /mode has 3");
  }
  File f = File::open_read(path);
  EXPECT_TRUE(f.open_dataset("time").is_scale());
  EXPECT_EQ(f.open_dataset("time").dims(), (Dims{5}));
  EXPECT_EQ(f.open_dataset("mode").read_ints(), (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(f.open_dataset("q").dims(), (Dims{5, 3}));
  EXPECT_TRUE(f.open_dataset("q").has_attr("DIMENSION_LIST"));
}

TEST(IoHdf5, InMemoryImageRoundTrip) {
  TempDir tmp;
  Bytes image;
  {
    File f = File::create_in_memory("mem", 4096);
    EXPECT_TRUE(f.in_memory());
    write_everything(f);
    {
      AppendOptions o;
      o.flush_rows = 7;
      AppendableDataset q = f.create_appendable("series", {2}, "1", "series", o);
      for (int i = 0; i < 20; ++i) {
        const double r[2] = {double(i), double(i * i)};
        q.append_row(r, 2);
      }
      EXPECT_NE(error_of([&] { f.close_to_image(); }).find("still open"), std::string::npos);
    }
    image = f.close_to_image();
  }
  ASSERT_TRUE(looks_like_hdf5(image));
  // The image was taken at the final close and trimmed to the stored EOF: it is a complete
  // file, and the same bytes open from memory and from disk.
  {
    File g = File::open_image(image, "image");
    EXPECT_FALSE(error_of([&] { check_everything(g); }).size());
    check_everything(g);
    Dataset s = g.open_dataset("series");
    EXPECT_EQ(s.dims(), (Dims{20, 2}));
    EXPECT_EQ(s.read_matrix()(19, 1), 361.0);
  }
  const std::string path = tmp / "from_memory.h5";
  write_bytes(path, image);
  File d = File::open_read(path);
  check_everything(d);
  // Cut in half, the image is rejected.
  Bytes half(image.begin(), image.begin() + static_cast<std::ptrdiff_t>(image.size() / 2));
  EXPECT_EQ(error_of([&] { File::open_image(half, "-"); }), "-: not an HDF5 file or truncated");
}

TEST(IoHdf5, TwoInMemoryFilesAtOnce) {
  File a = File::create_in_memory();
  File b = File::create_in_memory();
  a.set_int_attr("which", 1);
  b.set_int_attr("which", 2);
  Bytes ia = a.close_to_image(), ib = b.close_to_image();
  EXPECT_EQ(File::open_image(ia).int_attr("which"), 1);
  EXPECT_EQ(File::open_image(ib).int_attr("which"), 2);
}

TEST(IoHdf5, HandlesAreMoveOnlyAndCloseOnce) {
  static_assert(!std::is_copy_constructible_v<File>);
  static_assert(!std::is_copy_constructible_v<Dataset>);
  static_assert(!std::is_copy_constructible_v<AppendableDataset>);
  static_assert(std::is_nothrow_move_constructible_v<Group>);
  TempDir tmp;
  const std::string path = tmp / "m.h5";
  File f = File::create(path);
  Group g = f.create_group("g");
  Group h = std::move(g);
  EXPECT_FALSE(g.valid());  // NOLINT(bugprone-use-after-move)
  EXPECT_TRUE(h.valid());
  EXPECT_EQ(f.open_objects(), 1u);
  h = Group();
  EXPECT_EQ(f.open_objects(), 0u);
  AppendableDataset a = f.create_appendable("a", {}, "1", "a");
  a.append(1.0);
  AppendableDataset b;
  b = std::move(a);
  b.append(2.0);
  EXPECT_EQ(b.rows(), 2u);
  b = AppendableDataset();  // flushes and closes
  File moved = std::move(f);
  moved.close();
  EXPECT_EQ(File::open_read(path).open_dataset("a").read_doubles(), (std::vector<double>{1, 2}));
}

}  // namespace
