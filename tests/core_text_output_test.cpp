// Atomic text output: every text output of the tools (CSV, JSON, keys, the
// Tecplot export) goes through io::AtomicTextOutput: a temporary beside the target, fsynced and
// renamed on commit. A failure at any point, an exception thrown while the text is being
// produced included, leaves no temporary behind and an existing target untouched.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "h5/output.hpp"
#include "io/text_export.hpp"
#include "test_util.hpp"

namespace {

namespace fs = std::filesystem;
using taifun::test::TempDir;

// The file's text and the names in a directory (one line each: the helpers of io_atomic_test
// are local to it).
std::string text_of(const std::string& path) {
  std::ostringstream os;
  os << std::ifstream(path, std::ios::binary).rdbuf();
  return os.str();
}
std::vector<std::string> names(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  return out;
}

TEST(CoreTextOutput, AnExceptionWhileWritingLeavesTheTargetAndNoTemporary) {
  TempDir tmp;
  const std::string path = tmp / "table.csv";
  std::ofstream(path) << "old\n";
  // More than a buffer's worth, so that the temporary already holds text when the writer throws.
  const std::string line(1000, 'x');
  EXPECT_THROW(taifun::io::write_text_file(path,
                                           [&](std::ostream& os) {
                                             for (int i = 0; i < 200; ++i) os << line << '\n';
                                             throw std::runtime_error("writer failed");
                                           }),
               std::runtime_error);
  EXPECT_EQ(text_of(path), "old\n");
  EXPECT_EQ(names(tmp.dir), std::vector<std::string>{"table.csv"});
  // A new target: nothing at all is left.
  const std::string fresh = tmp / "new.csv";
  EXPECT_THROW(
      taifun::io::write_text_file(
          fresh, [](std::ostream&) { throw taifun::Error(taifun::ErrorKind::Input, "", "bad"); }),
      taifun::Error);
  EXPECT_FALSE(fs::exists(fresh));
  EXPECT_EQ(names(tmp.dir), std::vector<std::string>{"table.csv"});
  // And the same writer succeeds: the target replaced, no temporary.
  taifun::io::write_text_file(path, [](std::ostream& os) { os << "new\n"; });
  EXPECT_EQ(text_of(path), "new\n");
  EXPECT_EQ(names(tmp.dir), std::vector<std::string>{"table.csv"});
}

TEST(CoreTextOutput, AFailedTargetLeavesNothing) {
  TempDir tmp;
  // The directory does not exist: an I/O error, no file created anywhere.
  EXPECT_THROW(taifun::io::write_text_output(tmp / "missing/x.csv", "a,b\n"), taifun::Error);
  EXPECT_TRUE(names(tmp.dir).empty());
  try {
    taifun::io::write_text_output(tmp / "missing/x.csv", "a,b\n");
  } catch (const taifun::Error& e) {
    EXPECT_EQ(e.kind(), taifun::ErrorKind::Io);
  }
}

}  // namespace
