// Options structs validate themselves (Ceres' IsValid style): each bad field is refused by
// validate() with an Input error whose subject is the field, before any work. The analysis
// options (analysis_options_test.cpp), MotionOptions (analysis_motion_test.cpp) and the input
// Case (input_case_test.cpp) have their own tests.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "integrate/adams_bashforth.hpp"
#include "stability/boundary.hpp"
#include "test_util.hpp"

namespace {

template <class O>
using Spoiled = taifun::test::Spoiled<O>;
using taifun::test::expect_validate_names_each_field;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(OptionsValidate, IntegratorOptionsNameTheBadField) {
  using O = taifun::integrate::IntegratorOptions;
  expect_validate_names_each_field<O>({
      {"Integration order", [](O& o) { o.order = 0; }},
      {"Integration order", [](O& o) { o.order = 5; }},
      {"Delta tau", [](O& o) { o.dtau = 0; }},
      {"Delta tau", [](O& o) { o.dtau = kNaN; }},
      {"tau0", [](O& o) { o.tau0 = kNaN; }},
      {"max_tau", [](O& o) { o.max_tau = -1; }},
      {"flow_tolerance", [](O& o) { o.flow_tolerance = -1e-3; }},
      {"divergence_bound", [](O& o) { o.divergence_bound = 0; }},
  });
}

TEST(OptionsValidate, BoundaryOptionsNameTheBadField) {
  using O = taifun::stability::BoundaryOptions;
  expect_validate_names_each_field<O>({
      {"lambda_start", [](O& o) { o.lambda_start = 0; }},
      {"lambda_start", [](O& o) { o.lambda_start = INFINITY; }},
      {"growth_factor", [](O& o) { o.growth_factor = 1; }},
      {"lambda_limit", [](O& o) { o.lambda_limit = 0.5; }},
      {"rel_tolerance", [](O& o) { o.rel_tolerance = 0; }},
      {"max_factor", [](O& o) { o.max_factor = 1; }},
      {"locus",
       [](O& o) {
         o.locus = {10, 5};
       }},
      {"locus", [](O& o) { o.locus = {kNaN}; }},
  });
}

}  // namespace
