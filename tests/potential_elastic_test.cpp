// The potential-flow force of elastically restrained edges against an independent route: the
// direct wavenumber integral of the 2-D transfer function with the restrained beam's functions
// rebuilt in numpy from their definition (scripts/reference/potential_elastic_2d.py,
// scripts/reference/potential_reference_elastic_2d.json), against the exact Laplace transform of
// TAIFUN's ring kernels and the compressed transform the p-method uses (docs/structure.md,
// "Elastically restrained edges").
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <complex>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "aero/potential/admittance.hpp"
#include "aero/potential/compressed_transform.hpp"
#include "modes/beam_functions.hpp"

namespace {

using namespace taifun;
using namespace taifun::aero;
using cd = std::complex<double>;

TEST(PotentialElastic, TransformsMatchTheWavenumberIntegral) {
  std::ifstream in(std::string(TAIFUN_SOURCE_DIR) +
                   "/scripts/reference/potential_reference_elastic_2d.json");
  ASSERT_TRUE(in.good());
  const nlohmann::json cases = nlohmann::json::parse(in);
  ASSERT_GE(cases.size(), 3u);
  for (const auto& c : cases) {
    const double k = c["stiffness"].get<double>();
    const int n = c["nx"].get<int>();
    // The numpy functions are TAIFUN's (their frequencies agree) before the forces are compared;
    // 1e-8: the Ritz Gram matrix's condition (2e8) times round-off.
    for (int m = 1; m <= n; ++m)
      EXPECT_NEAR(modes::elastic_frequency(k, m) / c["omega"][m - 1].get<double>(), 1.0, 1e-8)
          << "k " << k << ", function " << m;
    AdmittanceSpec sp;
    sp.mach = c["mach"].get<double>();
    sp.aspect_ratio = 0.0;
    sp.edges = modes::Edge::Elastic;
    sp.stiffness_x = k;
    sp.modes_x = n;
    sp.modes_y = 1;
    sp.ds = 0.01;
    const cd p(c["p"][0].get<double>(), c["p"][1].get<double>());
    Eigen::MatrixXcd ref(n, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        ref(j, i) = cd(c["re"][j][i].get<double>(), c["im"][j][i].get<double>());
    const double scale = ref.cwiseAbs().maxCoeff();
    // 1e-6 of max |Q| (the potential-flow references' tolerance) plus the reference's own
    // estimated error (about 1e-10 here).
    const double tol = (1e-6 + c["est_rel_err"].get<double>()) * scale;
    const AdmittanceKernels K(sp);
    const double err = (K.laplace(p) - ref).cwiseAbs().maxCoeff();
    EXPECT_LT(err, tol) << "M " << sp.mach << ", k " << k
                        << ": max |Q - Q_ref| / max |Q_ref| = " << err / scale;
    const KernelTransform T(K);
    const double errc = (T.compressed()(p) - ref).cwiseAbs().maxCoeff();
    EXPECT_LT(errc, tol) << "compressed, M " << sp.mach << ", k " << k << ": " << errc / scale;
    std::printf("elastic check M=%g k=%g %d modes: exact %.2e, compressed %.2e (reference est %.1e)\n",
                sp.mach, k, n, err / scale, errc / scale, c["est_rel_err"].get<double>());
  }
}

}  // namespace
