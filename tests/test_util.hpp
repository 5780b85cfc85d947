#pragma once
// Shared helpers for the GoogleTest suite: named tolerances, printed expected vs actual.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace taifun::test {

// |actual - expected| <= rel * |expected|, with both values in the failure message.
inline ::testing::AssertionResult near_rel(double actual, double expected, double rel) {
  const double err = std::abs(actual - expected);
  if (err <= rel * std::abs(expected)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "expected " << expected << ", actual " << actual
                                       << ", relative error " << err / std::abs(expected)
                                       << " > tolerance " << rel;
}

inline std::string source_dir() { return TAIFUN_SOURCE_DIR; }
inline std::string binary_dir() { return TAIFUN_BINARY_DIR; }

}  // namespace taifun::test
