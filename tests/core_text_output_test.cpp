// Atomic text output (issue 13 item 3): every text output of the tools (CSV, JSON, keys, the
// Tecplot export) goes through io::AtomicTextOutput: a temporary beside the target, fsynced and
// renamed on commit. A failure at any point, an exception thrown while the text is being
// produced included, leaves no temporary behind and an existing target untouched.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/output.hpp"
#include "surface/text_export.hpp"
#include "test_util.hpp"

namespace {

namespace fs = std::filesystem;
using taifun::test::TempDir;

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

TEST(CoreTextOutput, AnExceptionWhileWritingLeavesTheTargetAndNoTemporary) {
  TempDir tmp;
  const std::string path = tmp / "table.csv";
  std::ofstream(path) << "old\n";
  // More than a buffer's worth, so that the temporary already holds text when the writer throws.
  const std::string line(1000, 'x');
  EXPECT_THROW(taifun::surface::write_text_file(path,
                                                [&](std::ostream& os) {
                                                  for (int i = 0; i < 200; ++i) os << line << '\n';
                                                  throw std::runtime_error("writer failed");
                                                }),
               std::runtime_error);
  EXPECT_EQ(slurp(path), "old\n");
  EXPECT_EQ(names_in(tmp.dir), std::vector<std::string>{"table.csv"});
  // A new target: nothing at all is left.
  const std::string fresh = tmp / "new.csv";
  EXPECT_THROW(
      taifun::surface::write_text_file(
          fresh, [](std::ostream&) { throw taifun::Error(taifun::ErrorKind::Input, "", "bad"); }),
      taifun::Error);
  EXPECT_FALSE(fs::exists(fresh));
  EXPECT_EQ(names_in(tmp.dir), std::vector<std::string>{"table.csv"});
  // And the same writer succeeds: the target replaced, no temporary.
  taifun::surface::write_text_file(path, [](std::ostream& os) { os << "new\n"; });
  EXPECT_EQ(slurp(path), "new\n");
  EXPECT_EQ(names_in(tmp.dir), std::vector<std::string>{"table.csv"});
}

TEST(CoreTextOutput, AFailedTargetLeavesNothing) {
  TempDir tmp;
  // The directory does not exist: an I/O error, no file created anywhere.
  EXPECT_THROW(taifun::io::write_text_output(tmp / "missing/x.csv", "a,b\n"), taifun::Error);
  EXPECT_TRUE(names_in(tmp.dir).empty());
  try {
    taifun::io::write_text_output(tmp / "missing/x.csv", "a,b\n");
  } catch (const taifun::Error& e) {
    EXPECT_EQ(e.kind(), taifun::ErrorKind::Io);
  }
}

}  // namespace
