// The rules every HDF5 read follows (lib/h5/hdf5.cpp): a read of more than the memory limit is
// refused before its buffer exists (Error(Input), naming --max-memory), and an input must be a
// regular file: a FIFO is refused without blocking the open.
#include <sys/stat.h>

#include <vector>

#include "core/limits.hpp"
#include "h5/hdf5.hpp"
#include "h5/output.hpp"
#include "test_util.hpp"

namespace {

using taifun::Error;
using taifun::ErrorKind;
using taifun::test::TempDir;
namespace io = taifun::io;

TEST(IoReadRules, AReadAboveTheMemoryLimitIsRefusedFirst) {
  TempDir tmp;
  {
    io::AtomicOutput out(tmp / "v.h5");
    const std::vector<double> v(1000, 1.5);
    out.file().write_vector("v", v, "1", "values");
    out.file().set_doubles_attr("a", v);
    out.commit();
  }
  const taifun::ResourceLimits before = taifun::process_limits();
  taifun::ResourceLimits small;
  small.max_memory_bytes = 4000;  // 500 doubles
  taifun::set_process_limits(small);
  const io::File f = io::File::open_read(tmp / "v.h5");
  std::string what;
  try {
    (void)f.open_dataset("v").read_doubles();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    what = e.what();
  }
  EXPECT_EQ(what, tmp / "v.h5" +
                      ":/v: dataset of 1000 values needs 7.81 KiB in memory (limit 3.91 KiB, "
                      "--max-memory)");
  what.clear();
  try {
    (void)f.doubles_attr("a");
  } catch (const Error& e) {
    what = e.what();
  }
  EXPECT_NE(what.find("attribute 'a' of 1000 values needs 7.81 KiB"), std::string::npos) << what;
  EXPECT_THROW((void)f.open_dataset("v").read_rows(0, 600), Error);
  EXPECT_EQ(f.open_dataset("v").read_rows(0, 400).size(), 400u) << "a window within the limit";
  taifun::set_process_limits(before);
  EXPECT_EQ(f.open_dataset("v").read_doubles().size(), 1000u);
}

TEST(IoReadRules, AFifoIsNeverOpened) {
  TempDir tmp;
  const std::string fifo = tmp / "f.h5";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(taifun::test::io_error_of([&] { (void)io::File::open_read(fifo); }),
            fifo + ": cannot open: a FIFO, not a regular file (HDF5 reads files by offset; send "
                   "a stream through '-' instead)");
  // Not following links (cache entries): a link is refused, its target untouched.
  {
    io::AtomicOutput out(tmp / "real.h5");
    out.commit();
  }
  std::filesystem::create_symlink(tmp / "real.h5", tmp / "link.h5");
  EXPECT_EQ(taifun::test::io_error_of([&] { (void)io::File::open_read(tmp / "link.h5", "", false); }),
            tmp / "link.h5" + ": cannot open (a symbolic link; not followed)");
  EXPECT_NO_THROW((void)io::File::open_read(tmp / "link.h5"));
}

TEST(IoReadRules, ACacheStyleOutputReplacesAFifoAndRefusesADevice) {
  TempDir tmp;
  const std::string fifo = tmp / "entry.h5";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  io::OutputOptions o;
  o.replace_special = true;
  {
    io::AtomicOutput out(fifo, o);
    EXPECT_FALSE(out.in_place());
    out.commit();
  }
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISREG(st.st_mode)) << "the FIFO is replaced by the file";
  EXPECT_EQ(taifun::test::io_error_of([&] { io::AtomicOutput out("/dev/null", o); }),
            "/dev/null: is a device, not a regular file; not replaced");
}

}  // namespace
