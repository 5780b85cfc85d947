// taifun::io output files: atomic rename, "-" as stdout/stdin, provenance attributes.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "core/error.hpp"
#include "h5/hdf5.hpp"
#include "h5/output.hpp"
#include "taifun/version.hpp"
#include "test_util.hpp"

namespace {

namespace fs = std::filesystem;
using taifun::Error;
using taifun::ErrorKind;
using namespace taifun::io;

using taifun::test::TempDir;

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

[[maybe_unused]] Bytes read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Runs f with file descriptor `fd` (0 or 1) temporarily replaced by `with`.
template <class F>
void with_fd(int fd, int with, F&& f) {
  std::fflush(stdout);
  int saved = ::dup(fd);
  ASSERT_GE(saved, 0);
  ASSERT_GE(::dup2(with, fd), 0);
  try {
    f();
  } catch (...) {
    ::dup2(saved, fd);
    ::close(saved);
    throw;
  }
  ::dup2(saved, fd);
  ::close(saved);
}

Bytes small_image() {
  File f = File::create_in_memory();
  f.set_string_attr("kind", "test");
  f.write_vector("x", std::vector<double>{1, 2, 3}, "m", "x");
  return f.close_to_image();
}

TEST(IoOutput, AtomicOutputAppearsOnlyAtCommit) {
  TempDir tmp;
  const std::string path = tmp / "run.h5";
  AtomicOutput out(path);
  // .<name>.tmp.<pid>.<random> beside the target (tests/io_atomic_test.cpp checks the form).
  const std::string temp = out.temp_path();
  EXPECT_EQ(temp.rfind(tmp / (".run.h5.tmp." + std::to_string(::getpid()) + "."), 0), 0u);
  out.file().write_vector("x", std::vector<double>{1, 2}, "m", "x");
  out.file().flush();
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(fs::exists(temp));
  out.commit();
  EXPECT_TRUE(out.committed());
  EXPECT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(temp));
  File f = File::open_read(path);
  EXPECT_EQ(f.open_dataset("x").read_doubles(), (std::vector<double>{1, 2}));
}

TEST(IoOutput, AbandonedOutputRemovesTemporaryAndKeepsOldFile) {
  TempDir tmp;
  const std::string path = tmp / "keep.h5";
  {
    AtomicOutput first(path);
    first.file().set_string_attr("version", "old");
    first.commit();
  }
  std::string temp;
  {
    AtomicOutput second(path);
    temp = second.temp_path();
    second.file().set_string_attr("version", "new");
    AppendableDataset a = second.file().create_appendable("a", {}, "1", "a");
    a.append(1.0);
    EXPECT_TRUE(fs::exists(temp));
    // Destroyed without commit (as when the run throws).
  }
  EXPECT_FALSE(fs::exists(temp));
  EXPECT_EQ(File::open_read(path).string_attr("version"), "old");
  for (const auto& e : fs::directory_iterator(tmp.dir))
    EXPECT_EQ(e.path().filename().string(), "keep.h5");
}

TEST(IoOutput, CommitRefusesWhileHandlesAreOpen) {
  TempDir tmp;
  const std::string path = tmp / "open.h5";
  AtomicOutput out(path);
  {
    Dataset d = out.file().write_vector("x", std::vector<double>{1}, "1", "x");
    EXPECT_NE(error_of([&] { out.commit(); }).find(path + ": cannot close: 1 object(s)"),
              std::string::npos);
    EXPECT_FALSE(fs::exists(path));
  }
  out.commit();
  EXPECT_TRUE(fs::exists(path));
  EXPECT_EQ(error_of([&] { AtomicOutput(tmp.dir.string()); }),
            tmp.dir.string() + ": output path is a directory");
}

TEST(IoOutput, StdoutGetsTheCompleteImage) {
  TempDir tmp;
  const std::string sink = tmp / "stdout.h5";
  int fd = ::open(sink.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ASSERT_GE(fd, 0);
  with_fd(1, fd, [] {
    AtomicOutput out("-");
    EXPECT_TRUE(out.to_stdout());
    EXPECT_TRUE(out.file().in_memory());
    out.file().set_string_attr("title", "to stdout");
    {
      AppendableDataset a = out.file().create_appendable("t", {}, "s", "time");
      for (int i = 0; i < 1000; ++i) a.append(i);
    }
    out.commit();
  });
  ::close(fd);
  File f = File::open_read(sink);
  EXPECT_EQ(f.string_attr("title"), "to stdout");
  EXPECT_EQ(f.open_dataset("t").dims(), (Dims{1000}));
  EXPECT_EQ(f.open_dataset("t").read_doubles().back(), 999.0);
}

TEST(IoOutput, BrokenPipeIsAnErrorNotACrash) {
  int p[2];
  ASSERT_EQ(::pipe(p), 0);
  ::close(p[0]);  // no reader
  std::string msg;
  with_fd(1, p[1], [&] {
    AtomicOutput out("-");
    out.file().set_int_attr("x", 1);
    msg = error_of([&] { out.commit(); });
  });
  ::close(p[1]);
  EXPECT_EQ(msg, "-: broken pipe");
}

TEST(IoOutput, RefusesToWriteBinaryToATerminal) {
  int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0)
    GTEST_SKIP() << "no pseudo-terminal available";
  int slave = ::open(::ptsname(master), O_RDWR | O_NOCTTY);
  ASSERT_GE(slave, 0);
  std::string msg;
  with_fd(1, slave, [&] { msg = error_of([] { AtomicOutput out("-"); }); });
  ::close(slave);
  ::close(master);
  EXPECT_EQ(msg, "-: refusing to write binary HDF5 to a terminal");
}

TEST(IoOutput, OpenInputFromStdinFileAndPipe) {
  TempDir tmp;
  const Bytes image = small_image();
  const std::string path = tmp / "in.h5";
  {
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(image.data()), std::streamsize(image.size()));
  }
  // Regular file on stdin: opened by path.
  int fd = ::open(path.c_str(), O_RDONLY);
  ASSERT_GE(fd, 0);
  with_fd(0, fd, [] {
    File f = open_input("-");
    EXPECT_FALSE(f.in_memory());
    EXPECT_EQ(f.file_name(), "-");
    EXPECT_EQ(f.string_attr("kind"), "test");
  });
  ::close(fd);

  // A pipe: read into memory; the writer runs concurrently (the image may exceed the pipe).
  auto through_pipe = [](const Bytes& bytes, auto&& check) {
    int p[2];
    ASSERT_EQ(::pipe(p), 0);
    std::thread writer([&] {
      std::size_t off = 0;
      while (off < bytes.size()) {
        ssize_t n = ::write(p[1], bytes.data() + off, bytes.size() - off);
        if (n <= 0) break;
        off += std::size_t(n);
      }
      ::close(p[1]);
    });
    with_fd(0, p[0], check);
    ::close(p[0]);
    writer.join();
  };
  through_pipe(image, [] {
    File f = open_input("-");
    EXPECT_TRUE(f.in_memory());
    EXPECT_EQ(f.open_dataset("x").read_doubles(), (std::vector<double>{1, 2, 3}));
  });
  Bytes half(image.begin(), image.begin() + std::ptrdiff_t(image.size() / 2));
  through_pipe(half, [] {
    EXPECT_EQ(error_of([] { open_input("-"); }), "-: not an HDF5 file or truncated");
  });
  const std::string text = "mach = 2\n";
  through_pipe(Bytes(text.begin(), text.end()), [] {
    EXPECT_EQ(error_of([] { open_input("-"); }), "-: not an HDF5 file or truncated");
  });
  through_pipe(Bytes{}, [] {
    EXPECT_EQ(error_of([] { open_input("-"); }), "-: not an HDF5 file or truncated");
  });
  ::setenv("TAIFUN_STDIN_MAX_BYTES", "100", 1);
  EXPECT_EQ(stdin_max_bytes(), 100u);
  through_pipe(image, [] {
    EXPECT_EQ(error_of([] { open_input("-"); }),
              "-: input larger than 100 bytes (raise TAIFUN_STDIN_MAX_BYTES)");
  });
  ::setenv("TAIFUN_STDIN_MAX_BYTES", "lots", 1);
  EXPECT_EQ(error_of([] { stdin_max_bytes(); }, ErrorKind::Usage),
            "TAIFUN_STDIN_MAX_BYTES: 'lots' is not a positive integer (bytes)");
  ::unsetenv("TAIFUN_STDIN_MAX_BYTES");
  EXPECT_EQ(stdin_max_bytes(), kDefaultStdinMaxBytes);

  EXPECT_EQ(error_of([&] { open_input(tmp / "nope.h5"); }),
            tmp / "nope.h5" + ": cannot open (No such file or directory)");
}

TEST(IoOutput, ShellQuoting) {
  EXPECT_EQ(shell_quote("taifun-run"), "taifun-run");
  EXPECT_EQ(shell_quote("--out=a/b.h5"), "--out=a/b.h5");
  EXPECT_EQ(shell_quote(""), "''");
  EXPECT_EQ(shell_quote("two words"), "'two words'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_quote("$HOME"), "'$HOME'");
  const char* argv[] = {"taifun-run", "case file.inp", "-o", "-", nullptr};
  EXPECT_EQ(shell_join(4, argv), "taifun-run 'case file.inp' -o -");
}

TEST(IoOutput, ProvenanceAttributes) {
  TempDir tmp;
  const std::string path = tmp / "prov.h5";
  const char* argv[] = {"taifun-run", "case.inp", "--title", "a b", nullptr};
  {
    File f = File::create(path);
    Group g = f.create_group("run");
    write_provenance(g, "taifun-run", 4, argv);
  }
  File f = File::open_read(path);
  Group g = f.open_group("run");
  EXPECT_EQ(g.string_attr("program"), "taifun-run");
  EXPECT_EQ(g.string_attr("version"), taifun::kVersion);
  EXPECT_EQ(g.string_attr("git_commit"), taifun::kGitCommit);
  EXPECT_EQ(g.string_attr("command_line"), "taifun-run case.inp --title 'a b'");
  const std::string created = g.string_attr("created");
  ASSERT_EQ(created.size(), 20u);  // YYYY-MM-DDTHH:MM:SSZ
  EXPECT_EQ(created[4], '-');
  EXPECT_EQ(created[10], 'T');
  EXPECT_EQ(created.back(), 'Z');
  EXPECT_EQ(f.string_attr("Conventions"), "CF-1.8");
  EXPECT_EQ(f.string_attr("title"), "TAIFUN taifun-run output");
  EXPECT_EQ(f.string_attr("history"), created + " taifun-run case.inp --title 'a b'");
  EXPECT_EQ(f.string_attr("source"),
            std::string("TAIFUN ") + taifun::kVersion + " (" + taifun::kGitCommit + ")");

  // On the root of a second file, with an explicit title; later runs prepend history lines.
  const std::string p2 = tmp / "prov2.h5";
  {
    File f2 = File::create(p2);
    write_provenance(f2, "taifun-analyze", 1, argv, "analysis");
    const char* again[] = {"taifun-surface", nullptr};
    write_provenance(f2, "taifun-surface", 1, again);
  }
  File f2 = File::open_read(p2);
  EXPECT_EQ(f2.string_attr("program"), "taifun-surface");
  EXPECT_EQ(f2.string_attr("title"), "analysis");
  const std::string h = f2.string_attr("history");
  EXPECT_NE(h.find(" taifun-surface\n"), std::string::npos) << h;
  EXPECT_NE(h.find(" taifun-run"), std::string::npos) << h;
}

}  // namespace
