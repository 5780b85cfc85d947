#pragma once
// One-dimensional modal integrals on a quadrature rule, shared by the plate's linear operators
// and the membrane tensor.
#include <Eigen/Dense>
#include <cstddef>
#include <vector>

#include "modes/beam_functions.hpp"

namespace taifun::structure::detail {

// I(a, b) = int A_a^(da) B_b^(db) over [0, 1].
inline Eigen::MatrixXd integral2(const modes::SampledFamily& A, int da,
                                 const modes::SampledFamily& B, int db,
                                 const modes::Quadrature& q) {
  const Eigen::Map<const Eigen::VectorXd> w(q.w.data(), static_cast<Eigen::Index>(q.w.size()));
  return A.values[da].transpose() * w.asDiagonal() * B.values[db];
}

// T(a, b, c) = int A_a^(da) B_b^(db) C_c^(dc) over [0, 1].
struct Triple {
  int na = 0, nb = 0, nc = 0;
  std::vector<double> v;
  double operator()(int a, int b, int c) const {
    return v[(static_cast<std::size_t>(a) * nb + b) * nc + c];
  }
};

inline Triple integral3(const modes::SampledFamily& A, int da, const modes::SampledFamily& B,
                        int db, const modes::SampledFamily& C, int dc,
                        const modes::Quadrature& q) {
  Triple t;
  t.na = A.count;
  t.nb = B.count;
  t.nc = C.count;
  t.v.assign(static_cast<std::size_t>(t.na) * t.nb * t.nc, 0.0);
  const auto& va = A.values[da];
  const auto& vb = B.values[db];
  const auto& vc = C.values[dc];
  const Eigen::Map<const Eigen::VectorXd> w(q.w.data(), static_cast<Eigen::Index>(q.w.size()));
  for (int a = 0; a < t.na; ++a)
    for (int b = 0; b < t.nb; ++b) {
      const Eigen::VectorXd ab = (va.col(a).array() * vb.col(b).array() * w.array()).matrix();
      const Eigen::VectorXd proj = vc.transpose() * ab;
      for (int c = 0; c < t.nc; ++c)
        t.v[(static_cast<std::size_t>(a) * t.nb + b) * t.nc + c] = proj(c);
    }
  return t;
}

}  // namespace taifun::structure::detail
