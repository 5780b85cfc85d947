// lib/surface: grid, shape matrix (eq. 3.35), frame selection, SurfaceRecorder round trip.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "input/config.hpp"
#include "input/parameters.hpp"
#include "integrate/integrate.hpp"
#include "run/simulation.hpp"
#include "h5/hdf5.hpp"
#include "structure/plate.hpp"
#include "surface/surface.hpp"

namespace {

using namespace taifun;
using surface::SurfaceSpec;

SurfaceSpec square_spec(modes::Edge edges, double r, int mx, int my, int nx, int ny) {
  SurfaceSpec s;
  s.edges = edges;
  s.aspect_ratio = r;
  s.modes_x = mx;
  s.modes_y = my;
  s.points_x = nx;
  s.points_y = ny;
  return s;
}

TEST(SurfaceGrid, PointsIncludeTheEdges) {
  EXPECT_EQ(surface::grid(1), std::vector<double>{0.5});
  EXPECT_EQ(surface::grid(2), (std::vector<double>{0.0, 1.0}));
  const auto g = surface::grid(5);
  ASSERT_EQ(g.size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(g[i], i / 4.0);
}

TEST(SurfaceGrid, ShapeMatrixEqualsThePlateModel) {
  for (const modes::Edge f : {modes::Edge::Pinned, modes::Edge::Clamped})
    for (const double r : {0.0, 1.0, 1.75}) {
      structure::PlateSpec ps;
      ps.poisson = 0.3;  // the nu of the references (Dowell's panels)
      ps.edges = f;
      ps.aspect_ratio = r;
      ps.modes_x = 4;
      ps.modes_y = r == 0.0 ? 1 : 2;
      ps.nonlinear = false;
      const structure::PlateModel plate(ps);
      SurfaceSpec s = square_spec(f, r, ps.modes_x, ps.modes_y, 7, 5);
      s.scale = 2.5;
      const surface::RowMatrix phit = surface::shape_matrix_t(s);
      ASSERT_EQ(phit.rows(), plate.size());
      ASSERT_EQ(phit.cols(), 35);
      const auto x = surface::grid(7), y = surface::grid(5);
      for (int j = 0; j < 5; ++j)
        for (int i = 0; i < 7; ++i) {
          const Eigen::RowVectorXd row = plate.shape_row(x[i], y[j]);
          for (int k = 0; k < plate.size(); ++k)
            EXPECT_NEAR(phit(k, j * 7 + i), 2.5 * row(k), 1e-14) << "k " << k << " i " << i;
        }
    }
}

TEST(SurfaceGrid, TwoDimensionalPanelDoesNotDependOnEta) {
  const SurfaceSpec s = square_spec(modes::Edge::Pinned, 0.0, 3, 1, 9, 4);
  const surface::SurfaceGrid g(s);
  Eigen::RowVectorXd q(3);
  q << 0.3, -0.1, 0.02;
  surface::RowMatrix w;
  g.evaluate(q, w);
  for (int j = 1; j < 4; ++j)
    for (int i = 0; i < 9; ++i) EXPECT_EQ(w(0, j * 9 + i), w(0, i));
  const double pi = std::numbers::pi;
  EXPECT_NEAR(w(0, 2),
              0.3 * std::sin(pi / 4) - 0.1 * std::sin(2 * pi / 4) + 0.02 * std::sin(3 * pi / 4),
              1e-15);
}

TEST(FrameSelector, PeriodStartAndWindows) {
  SurfaceSpec s = square_spec(modes::Edge::Pinned, 0.0, 1, 1, 2, 2);
  s.every = 2;
  s.start_tau = 0.1;
  s.windows = {{0.0, 0.3}, {0.7, 0.8}};
  const surface::FrameSelector sel(s);
  const double dt = 0.05;
  std::vector<std::uint64_t> got;
  for (std::uint64_t n = 0; n <= 20; ++n)
    if (sel(n, static_cast<double>(n) * dt)) got.push_back(n);
  // even samples, tau >= 0.1, tau in [0, 0.3] or [0.7, 0.8] (bounds inclusive)
  EXPECT_EQ(got, (std::vector<std::uint64_t>{2, 4, 6, 14, 16}));
  EXPECT_FALSE(sel.finished(0.8));
  EXPECT_TRUE(sel.finished(0.81));
  s.windows.clear();
  EXPECT_TRUE(surface::FrameSelector(s)(1000, 99.0));
  EXPECT_FALSE(surface::FrameSelector(s).finished(1e9));
}

TEST(SurfaceSpec, ValidationNamesTheIdentifier) {
  SurfaceSpec s = square_spec(modes::Edge::Pinned, 1.0, 2, 2, 0, 5);
  try {
    s.validate();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    EXPECT_NE(std::string(e.what()).find("No. of elements in x"), std::string::npos);
  }
  s.points_x = 3;
  s.windows = {{1.0, 0.5}};
  EXPECT_THROW(s.validate(), Error);
}

// Record a synthetic modal history, read the file back and compare with eq. 3.35 directly.
TEST(SurfaceRecorder, RoundTripSingleAndBlockFeeding) {
  SurfaceSpec s = square_spec(modes::Edge::Clamped, 1.0, 3, 2, 6, 4);
  s.scale = 10;
  s.every = 3;
  s.windows = {{0.0, 0.2}, {0.5, 1.0}};
  s.block = 5;  // several partial blocks
  const int K = s.modes(), steps = 101;
  surface::RowMatrix q(steps, K);
  std::vector<double> tau(steps);
  for (int n = 0; n < steps; ++n) {
    tau[n] = n * 0.01;
    for (int k = 0; k < K; ++k) q(n, k) = std::sin(0.3 * n + k) / (k + 1);
  }
  io::Bytes single, block;
  {
    io::File f = io::File::create_in_memory("single.h5");
    {
      surface::SurfaceRecorder rec(f, s);
      for (int n = 0; n < steps; ++n) rec.record(tau[n], q.row(n).transpose());
      EXPECT_EQ(rec.samples(), 101u);
      rec.close();
    }
    single = f.close_to_image();
  }
  {
    io::File f = io::File::create_in_memory("block.h5");
    {
      surface::SurfaceRecorder rec(f, s);
      rec.record_block(std::span<const double>(tau).subspan(0, 40), q.topRows(40));
      rec.record_block(std::span<const double>(tau).subspan(40), q.bottomRows(steps - 40));
      rec.close();
    }
    block = f.close_to_image();
  }
  for (io::Bytes* bytes : {&single, &block}) {
    io::File f = io::File::open_image(*bytes, "surface.h5");
    EXPECT_EQ(f.string_attr("taifun_file_kind"), "surface");
    EXPECT_EQ(f.string_attr("edges"), "clamped");
    const std::vector<double> t = f.open_dataset("time").read_doubles();
    const io::Dataset wds = f.open_dataset("w");
    ASSERT_EQ(wds.dims(), (io::Dims{t.size(), 4, 6}));
    std::vector<int> expect;
    for (int n = 0; n < steps; n += 3)
      if (tau[n] <= 0.2 + 1e-12 || tau[n] >= 0.5 - 1e-12) expect.push_back(n);
    ASSERT_EQ(t.size(), expect.size());
    const std::vector<double> w = wds.read_doubles();
    const auto x = surface::grid(6), y = surface::grid(4);
    for (std::size_t r = 0; r < expect.size(); ++r) {
      const int n = expect[r];
      EXPECT_EQ(t[r], tau[n]);
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 6; ++i) {
          double ref = 0;
          for (int k = 0; k < K; ++k)
            ref += q(n, k) * modes::eval(modes::Family::Clamped, s.m_of(k), x[i]) *
                   modes::eval(modes::Family::Clamped, s.n_of(k), y[j]);
          EXPECT_NEAR(w[(r * 4 + j) * 6 + i], 10 * ref, 1e-13);
        }
    }
    const io::Group in = f.open_group("input");
    EXPECT_EQ(in.int_attr("No. of elements in x"), 6);
    EXPECT_EQ(in.int_attr("No. of plot periods"), 2);
    EXPECT_DOUBLE_EQ(in.double_attr("End surface plot(2)"), 1.0);
  }
}

TEST(SurfaceRecorder, DestructorKeepsBufferedFrames) {
  SurfaceSpec s = square_spec(modes::Edge::Pinned, 0.0, 2, 1, 3, 1);
  s.block = 100;
  io::File f = io::File::create_in_memory("kept.h5");
  {
    surface::SurfaceRecorder rec(f, s);
    Eigen::VectorXd q(2);
    q << 1.0, 0.5;
    for (int n = 0; n < 7; ++n) rec.record(n * 0.1, q);
    // no close(): an exception unwinding taifun-run
  }
  io::File g = io::File::open_image(f.close_to_image(), "kept.h5");
  EXPECT_EQ(g.open_dataset("time").dims(), (io::Dims{7}));
  EXPECT_NEAR(g.open_dataset("w").read_doubles()[1], 1.0 + 0.5 * std::sin(std::numbers::pi), 1e-15);
}

TEST(SurfaceRecorder, SpecFromHistoryAttributes) {
  io::File f = io::File::create_in_memory("h.h5");
  f.set_string_attr("taifun_file_kind", "history");
  f.create_group("model").set_string_attr("edges", "clamped");
  f.create_group("derived").set_double_attr("aspect_ratio", 0.0);
  const std::vector<std::int64_t> m{1, 2, 3}, n{1, 1, 1};
  f.write_vector("mode_m", std::span<const std::int64_t>(m), "1", "m");
  f.write_vector("mode_n", std::span<const std::int64_t>(n), "1", "n");
  f.write_vector("time", std::span<const double>(std::vector<double>{0.0}), "1", "t");
  f.write_matrix("q", io::RowMatrix::Zero(1, 3), "1", "q");
  io::Group in = f.create_group("input");
  in.set_int_attr("No. of elements in x", 21);
  in.set_int_attr("No. of elements in y", 3);
  in.set_double_attr("Scaling", 5.0);
  in.set_int_attr("No. of plot periods", 2);
  in.set_double_attr("Start surface plot(1)", 1.0);
  in.set_double_attr("End surface plot(1)", 2.0);
  in.set_double_attr("Start surface plot(2)", 4.0);
  in.set_double_attr("End surface plot(2)", 4.5);
  in.set_string_attr("Write tecplot header", ".false.");
  const SurfaceSpec s = surface::spec_from_history(f);
  EXPECT_EQ(s.edges, modes::Edge::Clamped);
  EXPECT_EQ(s.aspect_ratio, 0.0);
  EXPECT_EQ(s.modes_x, 3);
  EXPECT_EQ(s.modes_y, 1);
  EXPECT_EQ(s.points_x, 21);
  EXPECT_EQ(s.points_y, 3);
  EXPECT_EQ(s.scale, 5.0);
  EXPECT_EQ(s.every, 1);
  ASSERT_EQ(s.windows.size(), 2u);
  EXPECT_EQ(s.windows[1].end, 4.5);
  EXPECT_FALSE(s.tecplot_header);
  f.set_string_attr("taifun_file_kind", "surface");
  EXPECT_THROW(surface::spec_from_history(f), Error);
}

}  // namespace

namespace {
TEST(SurfaceRecorder, OutputPathNextToTheHistory) {
  taifun::input::Configuration c;
  c.output.output_folder = "out";
  EXPECT_EQ(taifun::surface::surface_output_path(c, ""), "out/surface.h5");
  EXPECT_EQ(taifun::surface::surface_output_path(c, "-"), "out/surface.h5");
  EXPECT_EQ(taifun::surface::surface_output_path(c, "out/history.h5"), "out/surface.h5");
  EXPECT_EQ(taifun::surface::surface_output_path(c, "runs/a.h5"), "runs/a.surface.h5");
  EXPECT_EQ(taifun::surface::surface_output_path(c, "b.h5"), "b.surface.h5");
}
}  // namespace

// The wiring proposed for taifun-run (Plot surface solution): feed every time step of the
// integrator to a SurfaceRecorder built from the case; frames equal eq. 3.35 of the states.

namespace {
TEST(SurfaceRecorder, FedByTheIntegratorLikeTaifunRun) {
  using namespace taifun;
  const std::string raw =
      "Aerodynamic model = 'piston'\nBoundary constraints = 'clamped'\nAspect ratio = 1\n"
      "Mach number = 2\nLambda = 200\nDensity ratio = 0.01\nNumber of modes = 2\n"
      "Spanwise modes = 2\nDelta tau = 0.001\nMax tau = 0.1\nInitial velocity (1) = 0.05\n"
      "Plot surface solution = .true.\nNo. of elements in x = 9\nNo. of elements in y = 5\n"
      "Surface plot period = 5\nNo. of plot periods = 1\nStart surface plot(1) = 0.02\n"
      "End surface plot(1) = 0.08\nScaling = 3\n";
  const input::ParameterSet params = input::ParameterSet::parse(raw, "case.inp");
  const input::Configuration c = input::configure(params);
  integrate::Simulation sim = integrate::assemble(c);
  io::File f = io::File::create_in_memory("surface.h5");
  std::vector<std::pair<double, Eigen::VectorXd>> states;
  {
    surface::SurfaceRecorder rec(f, surface::spec_from_config(c));
    integrate::integrate(
        *sim.plate, *sim.aero, sim.flow, sim.options, sim.q0, sim.qdot0,
        [&](std::size_t, double tau, const Eigen::VectorXd& q, const Eigen::VectorXd&) {
          if (rec.record(tau, q)) states.emplace_back(tau, q);
          return true;
        });
    rec.close();
  }
  io::File g = io::File::open_image(f.close_to_image(), "surface.h5");
  const std::vector<double> t = g.open_dataset("time").read_doubles();
  const std::vector<double> w = g.open_dataset("w").read_doubles();
  ASSERT_EQ(t.size(), 13u);  // steps 20, 25, ..., 80
  ASSERT_EQ(states.size(), 13u);
  const auto x = surface::grid(9), y = surface::grid(5);
  for (std::size_t r = 0; r < t.size(); ++r) {
    EXPECT_NEAR(t[r], 0.02 + 0.005 * static_cast<double>(r), 1e-12);
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 9; ++i)
        EXPECT_NEAR(w[(r * 5 + j) * 9 + i], 3 * sim.plate->deflection(states[r].second, x[i], y[j]),
                    1e-14);
  }
}
}  // namespace
