// Files written by taifun::io must open in h5py, in xarray (netcdf4 and h5netcdf engines) and
// in ncdump: every dimension has a dimension-scale coordinate, strings are fixed-length, CF
// global attributes are present. Skipped where /usr/bin/python3 (with h5py + xarray) or ncdump
// is missing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "h5/hdf5.hpp"
#include "h5/output.hpp"
#include "test_util.hpp"

namespace {

namespace fs = std::filesystem;
using namespace taifun::io;

using taifun::test::TempDir;

const char* kPython = "/usr/bin/python3";

bool python_has(const std::string& modules) {
  if (!fs::exists(kPython)) return false;
  std::string cmd = std::string(kPython) + " -c 'import " + modules + "' >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

std::string find_ncdump() {
  for (const char* p : {"/usr/bin/ncdump", "/usr/local/bin/ncdump"})
    if (fs::exists(p)) return p;
  return "";
}

// Runs a shell command; returns its exit status and fills `output` with stdout+stderr.
int run(const std::string& cmd, const std::string& log, std::string& output) {
  int rc = std::system((cmd + " >" + log + " 2>&1").c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  output = ss.str();
  return rc;
}

constexpr int kSteps = 37;
constexpr int kModes = 4;
constexpr int kPoints = 5;

double q_value(int step, int mode) { return 0.01 * step + mode; }

// Builds a history-like file with every feature of the io layer, atomically.
void build_sample(const std::string& path) {
  AtomicOutput out(path);
  File& f = out.file();
  const char* argv[] = {"taifun-run", "case file.inp", nullptr};
  write_provenance(f, "taifun-run", 2, argv, "TAIFUN interop sample");
  f.set_double_attr("mach", 1.8);
  f.set_int_attr("modes", kModes);
  f.set_doubles_attr("damping", std::vector<double>{0.01, 0.02});
  f.set_ints_attr("mode_m", std::vector<std::int64_t>{1, 2, 3, 4});
  f.set_string_attr("note", "UTF-8 \xcf\x83 ok");
  {
    AppendOptions o;
    o.flush_rows = 8;
    o.deflate = 4;
    o.shuffle = true;
    AppendableDataset time = f.create_appendable("time", {}, "1", "non-dimensional time", o);
    time.dataset().make_scale("time");
    Dataset mode = f.create_index_scale("mode", kModes, "mode index");
    std::vector<double> xs{0.0, 0.25, 0.5, 0.75, 1.0};
    Dataset x = f.write_vector("x", xs, "1", "chordwise position x/a");
    x.make_scale("x");
    AppendableDataset q = f.create_appendable("q", {kModes}, "1", "modal amplitudes", o);
    q.dataset().attach_scale(time.dataset(), 0);
    q.dataset().attach_scale(mode, 1);
    AppendableDataset w = f.create_appendable("w", {kPoints}, "1", "deflection w/h", o);
    w.dataset().attach_scale(time.dataset(), 0);
    w.dataset().attach_scale(x, 1);
    for (int s = 0; s < kSteps; ++s) {
      time.append(0.5 * s);
      double row[kModes];
      for (int m = 0; m < kModes; ++m) row[m] = q_value(s, m);
      q.append_row(row, kModes);
      double wr[kPoints];
      for (int p = 0; p < kPoints; ++p) wr[p] = s * xs[static_cast<std::size_t>(p)];
      w.append_row(wr, kPoints);
    }
    RowMatrix k(kModes, kPoints);
    for (int i = 0; i < kModes; ++i)
      for (int j = 0; j < kPoints; ++j) k(i, j) = 10 * i + j;
    Dataset kd = f.write_matrix("k", k, "1", "a matrix [mode, x]");
    kd.attach_scale(mode, 0);
    kd.attach_scale(x, 1);

    Group g = f.create_group("results");
    std::vector<double> cube(2 * 3 * kModes);
    for (std::size_t i = 0; i < cube.size(); ++i) cube[i] = double(i);
    Dataset a = g.create_index_scale("case", 2, "case index");
    Dataset b = g.create_index_scale("component", 3, "component index");
    Dataset c3 = g.write_array("cube", cube, {2, 3, kModes}, "m", "3-D block");
    c3.attach_scale(a, 0);
    c3.attach_scale(b, 1);
    c3.attach_scale(mode, 2);  // a scale of the parent group
    g.write_text("input", "{\n  \"mach\": 1.8,\n  \"text\": \"it's \\\"quoted\\\"\"\n}\n",
                 "input parameters as JSON");
    g.set_string_attr("long_name", "results group");
  }
  out.commit();
}

const char* kCheckScript = R"PY(
import sys, numpy as np, h5py
path = sys.argv[1]
steps, modes, points = int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
def fail(msg):
    print("FAIL:", msg); sys.exit(1)

# --- h5py: structure, types, dimension scales ---
with h5py.File(path, "r") as f:
    for k in ("Conventions", "title", "history", "source"):
        if k not in f.attrs: fail("missing global attribute " + k)
    if f.attrs["Conventions"] != b"CF-1.8" and f.attrs["Conventions"] != "CF-1.8":
        fail("Conventions = %r" % f.attrs["Conventions"])
    q = f["q"]
    if q.shape != (steps, modes): fail("q shape %r" % (q.shape,))
    if q.maxshape[0] is not None: fail("q not unlimited")
    if q.chunks is None or q.compression != "gzip": fail("q not chunked/deflated")
    exp = np.array([[0.01 * s + m for m in range(modes)] for s in range(steps)])
    if not np.allclose(q[...], exp, rtol=0, atol=1e-12): fail("q values")
    if q.dims[0][0].name != "/time" or q.dims[1][0].name != "/mode": fail("q scales")
    def check_attrs(obj, where):
        for name in obj.attrs:
            if name in ("DIMENSION_LIST", "REFERENCE_LIST"): continue
            t = obj.attrs.get_id(name).get_type()
            if isinstance(t, h5py.h5t.TypeCompoundID): fail("compound attribute %s@%s" % (name, where))
            if isinstance(t, h5py.h5t.TypeStringID) and t.is_variable_str():
                fail("variable-length string attribute %s@%s" % (name, where))
    def visit(name, obj):
        check_attrs(obj, name)
        if isinstance(obj, h5py.Dataset):
            if obj.dtype.kind == "V": fail("compound dataset " + name)
            if h5py.check_string_dtype(obj.dtype) is not None and h5py.check_string_dtype(obj.dtype).length is None:
                fail("variable-length string dataset " + name)
            is_scale = obj.attrs.get("CLASS") == b"DIMENSION_SCALE"
            for ax in range(0 if is_scale else obj.ndim):  # a scale is its own coordinate
                if len(obj.dims[ax]) < 1: fail("%s axis %d has no dimension scale" % (name, ax))
            if "long_name" not in obj.attrs: fail("no long_name on " + name)
    check_attrs(f, "/")
    f.visititems(visit)
    txt = f["results/input"][()]
    if b"\"mach\": 1.8" not in txt: fail("text dataset %r" % txt)

# --- xarray with every engine available ---
import xarray as xr
engines = []
for eng, mod in (("netcdf4", "netCDF4"), ("h5netcdf", "h5netcdf")):
    try:
        __import__(mod); engines.append(eng)
    except ImportError:
        print("engine", eng, "not installed")
for eng in engines:
    with xr.open_dataset(path, engine=eng) as ds:
        if ds["q"].dims != ("time", "mode"): fail("%s: q dims %r" % (eng, ds["q"].dims))
        if ds["w"].dims != ("time", "x"): fail("%s: w dims %r" % (eng, ds["w"].dims))
        if ds["k"].dims != ("mode", "x"): fail("%s: k dims %r" % (eng, ds["k"].dims))
        if ds.sizes["time"] != steps: fail("%s: time size %d" % (eng, ds.sizes["time"]))
        if "time" not in ds.coords or "x" not in ds.coords: fail("%s: coordinates" % eng)
        if not np.allclose(ds["q"].values, exp): fail("%s: q values" % eng)
        if not np.allclose(ds["time"].values, 0.5 * np.arange(steps)): fail("%s: time" % eng)
        if ds.attrs["Conventions"] != "CF-1.8": fail("%s: Conventions %r" % (eng, ds.attrs["Conventions"]))
        if ds.attrs["title"] != "TAIFUN interop sample": fail("%s: title %r" % (eng, ds.attrs["title"]))
        if ds["q"].attrs["units"] != "1": fail("%s: units %r" % (eng, ds["q"].attrs["units"]))
        if ds["q"].attrs["long_name"] != "modal amplitudes": fail("%s: long_name" % eng)
        if int(ds.attrs["modes"]) != modes: fail("%s: modes attr" % eng)
        if abs(float(ds.attrs["mach"]) - 1.8) > 0: fail("%s: mach attr" % eng)
        if list(np.atleast_1d(ds.attrs["mode_m"])) != [1, 2, 3, 4]: fail("%s: int vector attr" % eng)
        if ds.attrs["note"] != "UTF-8 \u03c3 ok": fail("%s: utf8 attr %r" % (eng, ds.attrs["note"]))
    with xr.open_dataset(path, engine=eng, group="results") as g:
        if g["cube"].dims != ("case", "component", "mode"): fail("%s: cube dims %r" % (eng, g["cube"].dims))
        if g["cube"].values[1, 2, 3] != 1 * 3 * modes + 2 * modes + 3: fail("%s: cube values" % eng)
        t = g["input"].values
        t = t.item() if hasattr(t, "item") else t
        if isinstance(t, bytes): t = t.decode()
        if "\"mach\": 1.8" not in t: fail("%s: text %r" % (eng, t))
print("OK engines:", ",".join(engines))
)PY";

TEST(IoInterop, FilesOpenInH5pyAndXarray) {
  if (!python_has("h5py, xarray, numpy"))
    GTEST_SKIP() << kPython << " with h5py and xarray not available";
  TempDir tmp;
  const std::string path = tmp / "sample.h5";
  build_sample(path);
  const std::string script = tmp / "check.py";
  std::ofstream(script) << kCheckScript;
  std::string out;
  int rc = run(std::string(kPython) + " " + script + " " + path + " " + std::to_string(kSteps) +
                   " " + std::to_string(kModes) + " " + std::to_string(kPoints),
               tmp / "log.txt", out);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("OK engines:"), std::string::npos) << out;
}

TEST(IoInterop, NcdumpReadsTheFile) {
  const std::string ncdump = find_ncdump();
  if (ncdump.empty()) GTEST_SKIP() << "ncdump not available";
  TempDir tmp;
  const std::string path = tmp / "sample.h5";
  build_sample(path);
  std::string out;
  int rc = run(ncdump + " -h " + path, tmp / "h.txt", out);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("time = UNLIMITED"), std::string::npos) << out;
  EXPECT_NE(out.find("double q(time, mode)"), std::string::npos) << out;
  EXPECT_NE(out.find(":Conventions = \"CF-1.8\""), std::string::npos) << out;
  EXPECT_EQ(out.find("phony_dim"), std::string::npos) << out;  // every dimension has a scale
  rc = run(ncdump + " " + path, tmp / "all.txt", out);         // the data too (string dataset)
  EXPECT_EQ(rc, 0) << out;
}

TEST(IoInterop, MemoryImageWrittenToDiskOpensInH5py) {
  if (!python_has("h5py, numpy")) GTEST_SKIP() << kPython << " with h5py not available";
  TempDir tmp;
  Bytes image;
  {
    File f = File::create_in_memory("mem");
    f.set_string_attr("title", "from memory");
    f.write_matrix("m", RowMatrix::Identity(3, 3) * 2.0, "1", "matrix");
    {
      AppendableDataset a = f.create_appendable("t", {}, "1", "t");
      for (int i = 0; i < 100; ++i) a.append(i);
    }
    image = f.close_to_image();
  }
  const std::string path = tmp / "image.h5";
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(image.data()), std::streamsize(image.size()));
  const std::string script = tmp / "img.py";
  std::ofstream(script) << "import sys, h5py, numpy as np\n"
                           "f = h5py.File(sys.argv[1], 'r')\n"
                           "assert f.attrs['title'] in (b'from memory', 'from memory')\n"
                           "assert np.array_equal(f['m'][...], 2 * np.eye(3))\n"
                           "assert np.array_equal(f['t'][...], np.arange(100.0))\n"
                           "print('OK')\n";
  std::string out;
  int rc = run(std::string(kPython) + " " + script + " " + path, tmp / "log.txt", out);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("OK"), std::string::npos) << out;
}

}  // namespace
