// Options structs validate themselves (Ceres' IsValid style): each bad field is refused by
// validate() with an Input error whose subject is the field, before any work. The analysis
// options (analysis_options_test.cpp), MotionOptions (analysis_motion_test.cpp) and the input
// Case (input_case_test.cpp) have their own tests. The last tests check that an entry point
// refuses bad options before it does any work.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "aero/aero_model.hpp"
#include "aero/potential/admittance.hpp"
#include "aero/potential_flow.hpp"
#include "aero/potential_trajectory.hpp"
#include "analysis/lyapunov.hpp"
#include "core/error.hpp"
#include "input/load_case.hpp"
#include "integrate/integrate.hpp"
#include "run/case_run.hpp"
#include "h5/hdf5.hpp"
#include "io/text_export.hpp"
#include "stability/boundary.hpp"
#include "stability/linear.hpp"
#include "stability/tracking.hpp"
#include "jobs/driver.hpp"
#include "study/map.hpp"
#include "study/study.hpp"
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
      {"lambda_start", [](O& o) { o.lambda_start = -1; }},
      {"lambda_start", [](O& o) { o.lambda_start = INFINITY; }},
      {"growth_factor", [](O& o) { o.growth_factor = 1; }},
      {"lambda_limit", [](O& o) { o.lambda_limit = 0; }},
      {"lambda_limit", [](O& o) { o.lambda_limit = INFINITY; }},
      {"rel_tolerance", [](O& o) { o.rel_tolerance = 0; }},
      {"max_factor", [](O& o) { o.max_factor = 1; }},
      {"locus",
       [](O& o) {
         o.locus = {10, 5};
       }},
      {"locus", [](O& o) { o.locus = {kNaN}; }},
      {"check_modes", [](O& o) { o.check_modes = -1; }},
  });
}

TEST(OptionsValidate, CertifiedOptionsNameTheBadField) {
  using O = taifun::stability::CertifiedOptions;
  expect_validate_names_each_field<O>({
      {"lambda_start", [](O& o) { o.lambda_from = -1; }},
      {"lambda_start", [](O& o) { o.lambda_from = kNaN; }},
      {"growth_factor", [](O& o) { o.growth_factor = 1; }},
      {"lambda_limit", [](O& o) { o.lambda_limit = 0; }},
      {"lambda_limit", [](O& o) { o.lambda_limit = INFINITY; }},
      {"rel_tolerance", [](O& o) { o.rel_tolerance = 1; }},
      {"max_factor", [](O& o) { o.max_factor = 1; }},
      {"locus", [](O& o) { o.locus = {10, 5}; }},
      {"locus", [](O& o) { o.locus = {-1}; }},
  });
}

TEST(OptionsValidate, TrackOptionsNameTheBadField) {
  using O = taifun::stability::TrackOptions;
  expect_validate_names_each_field<O>({
      {"lambda_start", [](O& o) { o.lambda_start = 0; }},
      {"lambda_start", [](O& o) { o.lambda_start = kNaN; }},
      {"lambda_limit", [](O& o) { o.lambda_limit = 0.5; }},
      {"lambda_limit", [](O& o) { o.lambda_limit = INFINITY; }},
      {"onset_from", [](O& o) { o.onset_from = kNaN; }},
      {"max_factor", [](O& o) { o.max_factor = 1; }},
      {"rel_tolerance", [](O& o) { o.rel_tolerance = 0; }},
      {"rel_tolerance", [](O& o) { o.rel_tolerance = 1; }},
      {"locus",
       [](O& o) {
         o.locus = {10, kNaN};
       }},
  });
}

TEST(OptionsValidate, OnsetOptionsNameTheBadField) {
  using O = taifun::stability::OnsetOptions;
  expect_validate_names_each_field<O>({
      {"start", [](O& o) { o.start = kNaN; }},
      {"step", [](O& o) { o.step = 0; }},
      {"step", [](O& o) { o.step = -10; }},
      {"limit", [](O& o) { o.limit = -1; }},
      {"limit", [](O& o) { o.limit = INFINITY; }},
      {"rel_tolerance", [](O& o) { o.rel_tolerance = 0; }},
  });
}

TEST(OptionsValidate, PistonOptionsNameTheBadField) {
  using O = taifun::aero::PistonOptions;
  auto third = [](O& o) {
    o.theory = taifun::aero::PistonTheory::ThirdOrder;
    o.thickness_ratio = 0.01;
  };
  expect_validate_names_each_field<O>({
      {"Thickness ratio", [](O& o) { o.thickness_ratio = -0.01; }},
      {"Thickness ratio",
       [&](O& o) {
         third(o);
         o.thickness_ratio = 0;
       }},
      {"gamma",
       [&](O& o) {
         third(o);
         o.gamma = 1;
       }},
  });
  O ok;
  third(ok);
  EXPECT_NO_THROW(ok.validate());
}

TEST(OptionsValidate, PotentialFlowOptionsNameTheBadField) {
  using O = taifun::aero::PotentialFlowOptions;
  expect_validate_names_each_field<O>({
      {"Delta tau", [](O& o) { o.dtau = 0; }},
      {"Delta tau", [](O& o) { o.dtau = kNaN; }},
      {"Interpolation degree", [](O& o) { o.interpolation_nodes = 0; }},
      {"convolution_block", [](O& o) { o.convolution_block = -2; }},
      {"convolution_block", [](O& o) { o.convolution_block = 2; }},
      {"convolution_block", [](O& o) { o.convolution_block = 12; }},
  });
  for (int b : {-1, 0, 4, 64}) {
    O o;
    o.convolution_block = b;
    EXPECT_NO_THROW(o.validate()) << b;
  }
}

TEST(OptionsValidate, TrajectoryFlowOptionsNameTheBadField) {
  using O = taifun::aero::TrajectoryFlowOptions;
  expect_validate_names_each_field<O>({
      {"moment_order", [](O& o) { o.moment_order = -2; }},
      {"moment_order", [](O& o) { o.moment_order = 4; }},
      {"moment_tolerance", [](O& o) { o.moment_tolerance = 0; }},
      {"moment_tolerance", [](O& o) { o.moment_tolerance = kNaN; }},
  });
}

TEST(OptionsValidate, AccuracyOptionsNameTheBadField) {
  using O = taifun::aero::AccuracyOptions;
  expect_validate_names_each_field<O>({
      {"--min-points", [](O& o) { o.min_points = 0; }},
      {"--points-per-radian", [](O& o) { o.points_per_radian = -0.1; }},
      {"--points-per-radian", [](O& o) { o.points_per_radian = kNaN; }},
      {"--max-points", [](O& o) { o.max_points = 19; }},
      {"--threads", [](O& o) { o.threads = -1; }},
  });
}

TEST(OptionsValidate, ExportOptionsNameTheBadField) {
  using O = taifun::io::ExportOptions;
  expect_validate_names_each_field<O>({
      {"--digits", [](O& o) { o.digits = 0; }},
      {"--digits", [](O& o) { o.digits = 18; }},
  });
}

TEST(OptionsValidate, AppendOptionsNameTheBadField) {
  using O = taifun::io::AppendOptions;
  expect_validate_names_each_field<O>({
      {"flush_rows", [](O& o) { o.flush_rows = 0; }},
      {"deflate", [](O& o) { o.deflate = -1; }},
      {"deflate", [](O& o) { o.deflate = 10; }},
  });
}

TEST(OptionsValidate, LyapunovOptionsNameTheBadField) {
  using O = taifun::analysis::LyapunovOptions;
  expect_validate_names_each_field<O>({
      {"interval", [](O& o) { o.interval = 0; }},
      {"interval", [](O& o) { o.interval = INFINITY; }},
      {"d0", [](O& o) { o.d0 = 0; }},
      {"d0", [](O& o) { o.d0 = 0.1; }},
      {"align_fraction", [](O& o) { o.align_fraction = -0.1; }},
      {"align_fraction", [](O& o) { o.align_fraction = 1; }},
  });
}

TEST(OptionsValidate, CaseRunOptionsNameTheBadField) {
  using O = taifun::integrate::CaseRunOptions;
  expect_validate_names_each_field<O>({
      {"--output-every", [](O& o) { o.output_every = 0; }},
      {"--divergence-bound", [](O& o) { o.divergence_bound = 0; }},
      {"--divergence-bound", [](O& o) { o.divergence_bound = kNaN; }},
      {"argc", [](O& o) { o.argc = -1; }},
      {"argc", [](O& o) { o.argc = 2; }},  // without argv
  });
}

// The study and driver options hold the single run's options: a bad one is named as there.
TEST(OptionsValidate, StudyOptionsNameTheBadField) {
  using O = taifun::study::StudyOptions;
  expect_validate_names_each_field<O>({
      {"--threads", [](O& o) { o.threads = -1; }},
      {"--output-every", [](O& o) { o.run.output_every = 0; }},
  });
}

TEST(OptionsValidate, DriverOptionsNameTheBadField) {
  using O = taifun::study::DriverOptions;
  expect_validate_names_each_field<O>({
      {"--threads", [](O& o) { o.threads = -1; }},
      {"--divergence-bound", [](O& o) { o.run.divergence_bound = -1; }},
  });
}

TEST(OptionsValidate, PointOptionsNameTheBadField) {
  using O = taifun::study::PointOptions;
  expect_validate_names_each_field<O>({
      {"--lyapunov-interval", [](O& o) { o.lyapunov_interval = 0; }},
      {"--lyapunov-interval", [](O& o) { o.lyapunov_interval = kNaN; }},
      {"divergence_bound", [](O& o) { o.divergence_bound = 0; }},
  });
}

TEST(OptionsValidate, LoadOptionsNameTheBadField) {
  using O = taifun::input::LoadOptions;
  expect_validate_names_each_field<O>({
      {"--output-every", [](O& o) { o.output_every = 0; }},
      {"limits.max_steps", [](O& o) { o.limits.max_steps = 0; }},
      {"limits.max_output_bytes", [](O& o) { o.limits.max_output_bytes = kNaN; }},
      {"limits.max_memory_bytes", [](O& o) { o.limits.max_memory_bytes = -1; }},
      {"limits.max_runs", [](O& o) { o.limits.max_runs = 0; }},
  });
}

// The entry points validate before any work: the onset scan with a step of 0 would never end,
// the tracker would start Newton's method at lambda = 0.
TEST(OptionsValidate, EntryPointsRefuseBadOptionsFirst) {
  int calls = 0;
  taifun::stability::OnsetOptions onset;
  onset.step = 0;
  EXPECT_THROW(taifun::stability::find_onset(
                   [&](double, double*) {
                     ++calls;
                     return 1.0;
                   },
                   onset),
               taifun::Error);
  taifun::stability::TrackOptions track;
  track.lambda_start = 0;
  const taifun::stability::Characteristic T = [&](double, std::complex<double>, Eigen::MatrixXcd&,
                                                  Eigen::MatrixXcd&) { ++calls; };
  EXPECT_THROW(taifun::stability::track_roots(T, Eigen::VectorXd::Ones(1),
                                              Eigen::MatrixXd::Ones(1, 1), track),
               taifun::Error);
  EXPECT_EQ(calls, 0);
}

}  // namespace
