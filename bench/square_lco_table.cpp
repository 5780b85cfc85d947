// The converged LCO of the square pinned plate in modes (docs/structure.md, "Square plate LCO"),
// marched with the grid evaluation of the membrane force.
// Case: a/b = 1, pinned, immovable edges, nu = 0.3, classical piston theory at M = 2 with
// lambda/M = 800 and mu/M = 0.01 (lambda = 1600, mu = 0.02), ETD-AB4, q_1(0) = 0.1; the
// quantity: max |w/h| at (xi, eta) = (0.75, 0.5) over tau in [T - 10, T] (and over the 10 before,
// to show that the cycle has settled).
//   build/square_lco_table [DTAU] [T] [MX,...] [MY,...] [grid|tensor] [DIGITS]
//   defaults 5e-4 60 6,7,8,9,10,11,12 1,3,5 grid 5 (tensor: the old evaluation, to compare).
// Prints a markdown table; one run at a time (the machine is shared: run it under nice).
#include <time.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "aero/aero_model.hpp"
#include "integrate/integrate.hpp"
#include "structure/plate.hpp"

using namespace taifun;

namespace {

constexpr double kMach = 2.0, kLambdaOverMach = 800.0, kMuOverMach = 0.01;

std::vector<int> list(const char* s) {
  std::vector<int> v;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) v.push_back(std::atoi(item.c_str()));
  return v;
}

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Lco {
  double last = 0, before = 0;  // max |w/h|(0.75, 0.5) over [T-10, T] and [T-20, T-10]
  double seconds = 0;           // CPU time of the run (model build included)
  bool completed = false;
};

Lco run(int mx, int my, double dtau, double T, structure::MembraneEvaluation evaluation) {
  const double t0 = cpu_seconds();
  structure::PlateSpec s;
  s.edges = modes::Edge::Pinned;
  s.aspect_ratio = 1.0;
  s.modes_x = mx;
  s.modes_y = my;
  s.poisson = 0.3;
  s.nonlinear = true;
  s.immovable_edges = true;
  s.membrane = evaluation;
  const structure::PlateModel p(s);
  auto aero = aero::make_piston(p);
  integrate::IntegratorOptions o;
  o.method = integrate::Method::Exponential;
  o.dtau = dtau;
  o.max_tau = T;
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(p.size()), v0 = q0;
  q0(0) = 0.1;
  const Eigen::RowVectorXd row = p.shape_row(0.75, 0.5);
  Lco l;
  const auto summary = integrate::integrate(
      p, *aero, {kMach, kMach * kLambdaOverMach, kMach * kMuOverMach}, o, q0, v0,
      [&](std::size_t, double t, const Eigen::VectorXd& q, const Eigen::VectorXd&) {
        const double w = std::abs(row.dot(q));
        if (t > T - 10) l.last = std::max(l.last, w);
        else if (t > T - 20) l.before = std::max(l.before, w);
        return true;
      });
  l.completed = summary.status == integrate::Status::Completed;
  l.seconds = cpu_seconds() - t0;
  return l;
}

}  // namespace

int main(int argc, char** argv) {
  const double dtau = argc > 1 ? std::atof(argv[1]) : 5e-4;
  const double T = argc > 2 ? std::atof(argv[2]) : 60.0;
  const std::vector<int> mxs = list(argc > 3 ? argv[3] : "6,7,8,9,10,11,12");
  const std::vector<int> mys = list(argc > 4 ? argv[4] : "1,3,5");
  const std::string name = argc > 5 ? argv[5] : "grid";
  if (name != "grid" && name != "tensor") {
    std::fprintf(stderr, "square_lco_table: evaluation: must be grid or tensor, not '%s'\n", name.c_str());
    return 2;
  }
  const int digits = argc > 6 ? std::atoi(argv[6]) : 5;
  const auto evaluation =
      name == "grid" ? structure::MembraneEvaluation::Grid : structure::MembraneEvaluation::Tensor;
  std::printf("square pinned plate, piston theory M = %g, lambda/M = %g, mu/M = %g, nu = 0.3, "
              "immovable edges; ETD-AB4, dtau = %g, tau = %g; the %s evaluation\n",
              kMach, kLambdaOverMach, kMuOverMach, dtau, T, name.c_str());
  std::printf("max |w/h|(0.75, 0.5) over [%g, %g] (change from [%g, %g]); CPU time per run\n\n",
              T - 10, T, T - 20, T - 10);
  std::printf("| streamwise modes |");
  for (int my : mys) std::printf(" x %d spanwise |", my);
  std::printf("\n|---|");
  for (std::size_t i = 0; i < mys.size(); ++i) std::printf("---|");
  std::printf("\n");
  for (int mx : mxs) {
    std::printf("| %d |", mx);
    for (int my : mys) {
      const Lco l = run(mx, my, dtau, T, evaluation);
      if (!l.completed)
        std::printf(" diverged |");
      else
        std::printf(" %.*f (%+.0e; %.1f s) |", digits, l.last, l.last / l.before - 1, l.seconds);
      std::fflush(stdout);
    }
    std::printf("\n");
  }
}
