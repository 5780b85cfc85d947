// The atomic-output helpers: exclusive unpredictable temporaries, planted symlinks
// never followed, devices written in place, every write checked, stale temporaries of dead
// processes removed, signals, HDF5's clean-up after a failed close, the cache directory's
// permissions and symlinked entries, valid UTF-8 in HDF5 strings.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <string>
#include <vector>

#include "aero/potential/admittance.hpp"
#include "core/error.hpp"
#include "core/signals.hpp"
#include "cache/policy.hpp"
#include "io/admittance_cache.hpp"
#include "h5/hdf5.hpp"
#include "h5/output.hpp"
#include "test_util.hpp"

namespace {

namespace fs = std::filesystem;
using taifun::Error;
using taifun::ErrorKind;
using taifun::test::TempDir;
using namespace taifun::io;
using taifun::integrate::load_or_compute;

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

mode_t current_umask() {
  const mode_t m = ::umask(0);
  ::umask(m);
  return m;
}

TEST(IoAtomic, TemporaryNamesAreUnpredictableAndExclusive) {
  TempDir tmp;
  const std::string path = tmp / "run.h5";
  AtomicOutput a(path), b(path);
  const std::regex pattern(R"(\.run\.h5\.tmp\.)" + std::to_string(::getpid()) +
                           R"(\.[0-9a-f]{16})");
  EXPECT_TRUE(std::regex_match(fs::path(a.temp_path()).filename().string(), pattern))
      << a.temp_path();
  EXPECT_NE(a.temp_path(), b.temp_path());  // two outputs of one process do not collide
  EXPECT_EQ(fs::path(a.temp_path()).parent_path(), tmp.dir);
  // The old predictable name is not used.
  EXPECT_FALSE(fs::exists(tmp / (".run.h5.tmp." + std::to_string(::getpid()))));
}

TEST(IoAtomic, ExclusiveCreationNeverFollowsAPlantedSymlink) {
  TempDir tmp;
  std::ofstream(tmp / "victim") << "precious";
  fs::create_symlink(tmp / "victim", tmp / "link.h5");
  bool taken = false;
  File f = File::create_new(tmp / "link.h5", "link.h5", false, &taken);
  EXPECT_TRUE(taken);
  EXPECT_FALSE(f.valid());
  EXPECT_EQ(slurp(tmp / "victim"), "precious");
  // Without the retry flag it is an error, and still nothing is written through the link.
  EXPECT_NE(error_of([&] { File::create_new(tmp / "link.h5", "link.h5", false, nullptr); }), "");
  EXPECT_EQ(slurp(tmp / "victim"), "precious");
  EXPECT_TRUE(fs::is_symlink(tmp / "link.h5"));
}

TEST(IoAtomic, ModesFollowTheUmaskOrArePrivate) {
  TempDir tmp;
  const mode_t mask = current_umask();
  {
    AtomicOutput out(tmp / "a.h5");
    out.commit();
    AtomicTextOutput txt(tmp / "a.txt");
    txt.stream() << "x\n";
    txt.commit();
  }
  OutputOptions priv;
  priv.private_file = true;
  {
    AtomicOutput out(tmp / "p.h5", priv);
    out.commit();
    AtomicTextOutput txt(tmp / "p.txt", priv);
    txt.commit();
  }
  auto mode = [&](const char* n) {
    struct stat st {};
    EXPECT_EQ(::stat((tmp / n).c_str(), &st), 0);
    return st.st_mode & 0777;
  };
  EXPECT_EQ(mode("a.h5"), 0666u & ~mask);
  EXPECT_EQ(mode("a.txt"), 0666u & ~mask);
  EXPECT_EQ(mode("p.h5"), 0600u);
  EXPECT_EQ(mode("p.txt"), 0600u);
}

TEST(IoAtomic, TextOutputIsAtomicAndRemovedOnFailure) {
  TempDir tmp;
  const std::string path = tmp / "out.csv";
  std::ofstream(path) << "old\n";
  {
    AtomicTextOutput out(path);
    out.stream() << "new\n";
    out.flush();
    EXPECT_EQ(slurp(path), "old\n");  // not yet
    EXPECT_TRUE(fs::exists(out.temp_path()));
    // destroyed without commit (an exception)
  }
  EXPECT_EQ(slurp(path), "old\n");
  EXPECT_EQ(names_in(tmp.dir), std::vector<std::string>{"out.csv"});
  write_text_output(path, "new\n");
  EXPECT_EQ(slurp(path), "new\n");
  EXPECT_EQ(names_in(tmp.dir), std::vector<std::string>{"out.csv"});
}

// Private device nodes (as root), so that a regression cannot replace the system's devices;
// /dev/null and /dev/full themselves only once the private nodes survived.
void check_devices(const std::string& null_dev, const std::string& full_dev) {
  {
    AtomicOutput out(null_dev);
    EXPECT_TRUE(out.in_place());
    EXPECT_TRUE(out.temp_path().empty());
    out.file().write_vector("x", std::vector<double>{1, 2, 3}, "1", "x");
    out.commit();
  }
  write_text_output(null_dev, "discarded\n");
  struct stat st {};
  ASSERT_EQ(::stat(null_dev.c_str(), &st), 0);
  ASSERT_TRUE(S_ISCHR(st.st_mode)) << null_dev << " was replaced";
  // The full device: the loss is an I/O error, the device stays.
  const std::string h5 = error_of([&] {
    AtomicOutput out(full_dev);
    out.file().write_vector("x", std::vector<double>{1, 2, 3}, "1", "x");
    out.commit();
  });
  EXPECT_EQ(h5, full_dev + ": cannot write (No space left on device)");
  EXPECT_EQ(error_of([&] { write_text_output(full_dev, "lost\n"); }),
            full_dev + ": cannot write (No space left on device)");
  ASSERT_EQ(::stat(full_dev.c_str(), &st), 0);
  ASSERT_TRUE(S_ISCHR(st.st_mode)) << full_dev << " was replaced";
}

TEST(IoAtomic, DevicesAreWrittenInPlace) {
  TempDir tmp;
  const std::string null_dev = tmp / "null", full_dev = tmp / "full";
  if (::mknod(null_dev.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0 &&
      ::mknod(full_dev.c_str(), S_IFCHR | 0666, makedev(1, 7)) == 0) {
    check_devices(null_dev, full_dev);
    if (HasFatalFailure()) return;
  }
  check_devices("/dev/null", "/dev/full");
}

TEST(IoAtomic, FifoIsWrittenInPlace) {
  TempDir tmp;
  const std::string fifo = tmp / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // the reader
    std::ifstream in(fifo, std::ios::binary);
    std::ofstream(tmp / "got") << in.rdbuf();
    ::_exit(0);
  }
  write_text_output(fifo, "through the fifo\n");
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_EQ(slurp(tmp / "got"), "through the fifo\n");
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
}

TEST(IoAtomic, StaleTemporariesOfDeadProcessesAreRemoved) {
  TempDir tmp;
  const std::string target = tmp / "h.h5";
  pid_t dead = ::fork();  // a pid that surely belongs to no process any more
  ASSERT_GE(dead, 0);
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);
  const std::string p = temp_prefix(target);
  EXPECT_EQ(p, tmp / ".h.h5.tmp.");
  const std::string stale = p + std::to_string(dead) + ".0123456789abcdef";
  const std::string alive = p + std::to_string(::getppid()) + ".0123456789abcdef";
  const std::string other = p + std::to_string(dead) + ".something";
  const std::string link = p + std::to_string(dead) + ".fedcba9876543210";
  for (const std::string& f : {stale, alive, other}) std::ofstream(f) << "x";
  std::ofstream(tmp / "victim") << "precious";
  fs::create_symlink(tmp / "victim", link);
  EXPECT_EQ(remove_stale_temporaries(target), 1u);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(alive));
  EXPECT_TRUE(fs::exists(other));
  EXPECT_TRUE(fs::is_symlink(link));  // not ours to judge: left alone
  EXPECT_EQ(slurp(tmp / "victim"), "precious");
  // A new output removes them too.
  std::ofstream(stale) << "x";
  AtomicOutput out(target);
  EXPECT_FALSE(fs::exists(stale));
}

TEST(IoAtomic, OutputThatIsAnInputIsRefused) {
  TempDir tmp;
  std::ofstream(tmp / "case.inp") << "Lambda = 3\n";
  fs::create_hard_link(tmp / "case.inp", tmp / "alias.inp");
  EXPECT_EQ(
      error_of([&] { refuse_output_overwriting_input(tmp / "alias.inp", {tmp / "case.inp"}); }),
      tmp / "alias.inp" + ": is the input file " + tmp / "case.inp" + "; choose another output");
  EXPECT_EQ(error_of([&] { refuse_output_overwriting_input(tmp / "new.h5", {tmp / "case.inp"}); }),
            "");
  EXPECT_EQ(error_of([&] { refuse_output_overwriting_input("-", {"-", tmp / "case.inp"}); }), "");
}

TEST(IoAtomic, FileSystemErrorsAreIoErrorsNamingThePath) {
  TempDir tmp;
  std::ofstream(tmp / "plain") << "x";
  try {
    create_parent_directories(tmp / "plain/sub/x.h5");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Io);
    EXPECT_EQ(std::string(e.what()).rfind(tmp / "plain/sub" + ": cannot create directory (", 0), 0u)
        << e.what();
  }
  const std::string msg = error_of([&] { AtomicOutput out(tmp / "plain/x.h5"); });
  EXPECT_EQ(msg, tmp / "plain/x.h5" + ": cannot write (Not a directory)");
  EXPECT_EQ(error_of([&] { AtomicTextOutput out(tmp / "missing/x.txt"); }),
            tmp / "missing/x.txt" + ": cannot create (No such file or directory)");
}

TEST(IoAtomic, SignalStopsTheCommitAndRemovesTheTemporary) {
  TempDir tmp;
  taifun::install_signal_handlers();
  taifun::clear_interrupted();
  std::string temp;
  {
    AtomicOutput out(tmp / "h.h5");
    temp = out.temp_path();
    ::raise(SIGTERM);  // the handler only records it
    EXPECT_EQ(taifun::interrupted(), SIGTERM);
    EXPECT_THROW(out.commit(), taifun::Interrupted);
  }
  EXPECT_FALSE(fs::exists(temp));
  EXPECT_FALSE(fs::exists(tmp / "h.h5"));
  EXPECT_THROW(write_text_output(tmp / "t.txt", "x"), taifun::Interrupted);
  EXPECT_EQ(names_in(tmp.dir), std::vector<std::string>{});
  {
    // A file that records the interruption itself (a history) is published.
    AtomicOutput out(tmp / "kept.h5");
    out.file().set_string_attr("status", "interrupted");
    out.commit(Commit::EvenIfInterrupted);
  }
  EXPECT_TRUE(fs::exists(tmp / "kept.h5"));
  EXPECT_EQ(taifun::interrupt_exit_code(2), 128 + SIGTERM);
  taifun::clear_interrupted();
  EXPECT_EQ(taifun::interrupt_exit_code(2), 2);
  taifun::install_signal_handlers();  // SA_RESETHAND removed it
}

// A write error at close used to leave the file registered with HDF5, whose clean-up at exit
// then crashed (SIGSEGV). A child process writes under RLIMIT_FSIZE and exits normally.
TEST(IoAtomic, FailedCloseDoesNotCrashAtExit) {
  TempDir tmp;
  const std::string path = tmp / "big.h5";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    struct rlimit rl {};
    rl.rlim_cur = rl.rlim_max = 64 * 1024;
    ::setrlimit(RLIMIT_FSIZE, &rl);
    int code = 1;
    try {
      AtomicOutput out(path);
      AppendableDataset a = out.file().create_appendable("w", {64}, "1", "w");
      std::vector<double> row(64, 1.0);
      for (int i = 0; i < 4000; ++i) a.append_row(row);
      a.close();
      out.commit();
    } catch (const Error& e) {
      code = std::string(e.what()).find("File too large") != std::string::npos ? 0 : 3;
    }
    std::exit(code);  // runs the atexit clean-up
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "child killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(names_in(tmp.dir), std::vector<std::string>{});  // no temporary left
}

TEST(IoAtomic, InvalidUtf8IsStoredAsValidUtf8) {
  File f = File::create_in_memory();
  f.set_string_attr("latin1", "caf\xe9");
  f.set_string_attr("utf8", "caf\xc3\xa9");
  f.set_string_attr("overlong", "\xc0\xaf");
  f.write_text("text",
               "a\xff"
               "b",
               "raw");
  EXPECT_EQ(f.string_attr("latin1"), "caf\xef\xbf\xbd");
  EXPECT_EQ(f.string_attr("utf8"), "caf\xc3\xa9");  // valid UTF-8 is kept as it is
  EXPECT_EQ(f.string_attr("overlong"), "\xef\xbf\xbd\xef\xbf\xbd");
  EXPECT_EQ(f.open_dataset("text").read_text(),
            "a\xef\xbf\xbd"
            "b");
}

taifun::aero::AdmittanceSpec small_spec() {
  taifun::aero::AdmittanceSpec s;
  s.mach = 2.0;
  s.aspect_ratio = 0.0;
  s.edges = taifun::modes::Edge::Pinned;
  s.modes_x = 3;
  s.modes_y = 1;
  s.ds = 0.05;
  return s;
}

TEST(IoAtomic, CacheDirectoryIsPrivateAndCheckedLikeSsh) {
  TempDir tmp;
  CacheOptions co;
  co.dir = tmp / "cache";
  std::string origin;
  load_or_compute(small_spec(), {}, co, &origin);
  struct stat st {};
  ASSERT_EQ(::stat(co.dir.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0700u);
  const std::string entry = cache_path(small_spec(), {}, co);
  ASSERT_EQ(::stat(entry.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);

  ::chmod(co.dir.c_str(), 0777);
  try {
    load_or_compute(small_spec(), {}, co, &origin);
    ADD_FAILURE() << "a world-writable cache directory was used";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Io);
    EXPECT_NE(std::string(e.what()).find("refusing the cache directory: group- or world-writable"),
              std::string::npos)
        << e.what();
  }
  ::chmod(co.dir.c_str(), 0720);
  EXPECT_NE(error_of([&] { load_or_compute(small_spec(), {}, co, &origin); }), "");
  ::chmod(co.dir.c_str(), 0755);  // readable by others is fine (as ssh)
  load_or_compute(small_spec(), {}, co, &origin);
  EXPECT_EQ(origin, "cache");
}

TEST(IoAtomic, SymlinkedCacheEntryIsNeverFollowed) {
  TempDir tmp;
  CacheOptions co;
  co.dir = tmp / "cache";
  std::string origin;
  load_or_compute(small_spec(), {}, co, &origin);
  const std::string entry = cache_path(small_spec(), {}, co);
  // A planted (valid!) table behind a link: not served.
  fs::rename(entry, tmp / "planted.h5");
  const std::string before = slurp(tmp / "planted.h5");
  fs::create_symlink(tmp / "planted.h5", entry);
  ::testing::internal::CaptureStderr();
  load_or_compute(small_spec(), {}, co, &origin);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(origin, "computed");
  EXPECT_NE(err.find("is a symbolic link, not a regular file; not used"), std::string::npos) << err;
  EXPECT_FALSE(fs::is_symlink(entry));  // replaced by a regular entry
  EXPECT_TRUE(fs::is_regular_file(entry));
  EXPECT_EQ(slurp(tmp / "planted.h5"), before);  // never written through
  load_or_compute(small_spec(), {}, co, &origin);
  EXPECT_EQ(origin, "cache");
}

}  // namespace
