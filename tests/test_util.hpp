#pragma once
// Shared helpers for the GoogleTest suite: named tolerances, printed expected vs actual.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <system_error>
#include <vector>

#include "core/error.hpp"

namespace taifun::test {

// |actual - expected| <= rel * |expected|, with both values in the failure message.
inline ::testing::AssertionResult near_rel(double actual, double expected, double rel) {
  const double err = std::abs(actual - expected);
  if (err <= rel * std::abs(expected)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "expected " << expected << ", actual " << actual << ", relative error "
         << err / std::abs(expected) << " > tolerance " << rel;
}

// A fresh directory per test (named after the test and the process), removed afterwards.
struct TempDir {
  std::filesystem::path dir;
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = std::filesystem::temp_directory_path() /
          ("taifun_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
           std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string operator/(const std::string& name) const { return (dir / name).string(); }
};

// An options struct with one field spoiled, and the field its validate() must name.
template <class Options>
struct Spoiled {
  std::string field;
  std::function<void(Options&)> spoil;
};

// Each spoiled copy of the default Options makes validate() throw an Input error whose subject
// is the field (the message starts with "<field>: "); the defaults themselves are valid.
template <class Options>
void expect_validate_names_each_field(const std::vector<Spoiled<Options>>& cases) {
  EXPECT_NO_THROW(Options{}.validate()) << "the defaults must be valid";
  for (const auto& c : cases) {
    Options o;
    c.spoil(o);
    try {
      o.validate();
      ADD_FAILURE() << "expected an Input error naming " << c.field << ", got none";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::Input) << e.what();
      EXPECT_EQ(e.subject(), c.field) << "expected subject '" << c.field << "', actual '"
                                      << e.subject() << "' (" << e.what() << ")";
      EXPECT_EQ(std::string(e.what()).rfind(c.field + ": ", 0), 0u)
          << "expected the message to start with '" << c.field << ": ', actual '" << e.what()
          << "'";
    }
  }
}

// The message of the Error that `read` throws, which must be an Io error ("" if it throws
// none): the readers' refusals of a damaged or foreign file.
template <class Read>
std::string io_error_of(Read&& read) {
  try {
    read();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Io) << e.what();
    return e.what();
  }
  return "";
}

inline std::string source_dir() { return TAIFUN_SOURCE_DIR; }
inline std::string binary_dir() { return TAIFUN_BINARY_DIR; }

}  // namespace taifun::test
