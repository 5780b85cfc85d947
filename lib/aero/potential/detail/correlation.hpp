#pragma once
// Mode families and their cross-correlation functions, the building blocks of the
// linearized-potential admittance kernels (docs/potential-flow.md, section 4).
//
// A 1-D mode X_m on [0,1] (extended by zero outside) is a finite sum of complex
// exponentials exp(i pi q xi) with integer q.  The cross-correlation
//
//   C_ij(v) = int X_i(xi) X_j(xi + v) dxi            (mode i at xi, test function j at xi+v)
//
// is, for 0 <= v <= 1, a trigonometric polynomial with linear coefficients
//   sum_k (a_k + b_k v) cos(k pi v) + (c_k + d_k v) sin(k pi v),
// it vanishes for v >= 1, and C_ij(-v) = C_ji(v).  The kernels need C, C' and C'' on [0,1]:
//   C'_ij(v)  = -int_0^{1-v} X_i'(xi) X_j(xi+v) dxi,
//   C''_ij(v) = -int_0^{1-v} X_i'(xi) X_j'(xi+v) dxi,
// valid because the zero-extended modes are continuous (X(0) = X(1) = 0 for both families).
#include <complex>
#include <utility>
#include <vector>

#include "modes/beam_functions.hpp"

namespace taifun::aero {

namespace potential_detail {

// The exponential-sum form of the modes is the mode family's (modes/beam_functions.hpp).
using modes::ExpSum;

// sum_k (a_k + b_k v) cos(k pi v) + (c_k + d_k v) sin(k pi v), terms with k <= kmax.
struct TrigPoly {
  std::vector<int> k;
  std::vector<double> a, b, c, d;
  // trig tables: cs[k] = cos(k pi v), sn[k] = sin(k pi v)
  double eval(double v, const double* cs, const double* sn) const {
    double r = 0.0;
    for (std::size_t t = 0; t < k.size(); ++t) {
      const int q = k[t];
      r += (a[t] + b[t] * v) * cs[q] + (c[t] + d[t] * v) * sn[q];
    }
    return r;
  }
  double eval(double v) const;  // convenience (builds its own table)
  int kmax() const;
};

// int_0^{1-v} f(xi) g(xi+v) dxi for 0 <= v <= 1 as a TrigPoly.
TrigPoly correlate(const ExpSum& f, const ExpSum& g);

// All cross-correlations of one family with n modes: index i*n + j (mode i, test j).
struct FamilyCorrelation {
  modes::Family family = modes::Family::Pinned;
  int n = 0;
  int kmax = 0;
  std::vector<TrigPoly> c0, c1, c2;  // C, C', C'' on [0,1]
  FamilyCorrelation() = default;
  FamilyCorrelation(modes::Family family, int n);
};

// cs[k] = cos(k pi v), sn[k] = sin(k pi v) for k = 0..kmax (arrays of size kmax+1).
void trig_table(double v, int kmax, double* cs, double* sn);

}  // namespace potential_detail
}  // namespace taifun::aero
