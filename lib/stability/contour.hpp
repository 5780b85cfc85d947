#pragma once
// Counting and finding the roots of a matrix function T(p) (det T(p) = 0) in a region of the
// complex plane, for the certified flutter onset (stability/certified.hpp, docs/boundary-method.md):
//
//  - the argument principle: the number of roots inside a closed path is the winding number of
//    det T along it. What is sampled is the deflated function
//        h(p) = det T(p) / prod_j (p - z_j)^{e_j},
//    the known roots z_j (and any other points with integer powers e_j) divided out exactly: its
//    argument is smooth wherever no unknown root is near the path, so few samples resolve it,
//    and the winding of h is (roots inside) - (known roots inside, with their powers). Each
//    segment of the path is accepted when the principal change of arg h between its ends is
//    small AND agrees with the trapezoidal integral of d(log h)/dp = tr(T^-1 T') - sum e_j / (p -
//    z_j) (and the same for log |h|); otherwise it is halved. An unresolved change of 2 pi
//    between two samples would have to escape both tests.
//  - Beyn's contour-integral method (W.-J. Beyn, Linear Algebra Appl. 436, 2012): the moments
//    A_k = (1/2 pi i) closed-integral z^k T(z)^{-1} V dz over a circle (trapezoidal rule,
//    exponentially convergent) give, by an SVD of A_0, a small matrix whose eigenvalues are
//    every root inside the circle, multiple and coalescing roots included, with their
//    eigenvectors.
#include <Eigen/Dense>
#include <complex>
#include <functional>
#include <string>
#include <vector>

namespace taifun::stability {

// T(p) and, when dT is not null, dT/dp (n x n).
using MatrixFunction =
    std::function<void(std::complex<double> p, Eigen::MatrixXcd& T, Eigen::MatrixXcd* dT)>;

// A factor (p - z)^power divided out of det T.
struct Deflation {
  std::complex<double> z;
  int power = 1;
};

struct ArgumentOptions {
  double max_arg_step = 0.7;   // rad: |change of arg h| over an accepted segment
  double max_mismatch = 0.15;  // rad (and in log |h|): principal change vs the trapezoid
  long max_evaluations = 40000;
  double min_segment = 1e-11;  // relative to the path's length: below it the path is refused
};

struct ArgumentChange {
  bool ok = false;  // false: a segment could not be resolved (a root on the path), or the
                    // evaluation budget ran out; `why` says which
  double change = 0;  // the change of arg h along the path (rad)
  long evaluations = 0;
  double min_abs_log = 0;  // smallest log |h| met (how close the path came to an unknown root)
  std::string why;
};

// The change of arg h along the polyline through `vertices` (in order; closed when the last
// equals the first), each edge first cut into `pieces` equal segments.
ArgumentChange argument_change(const MatrixFunction& T, const std::vector<std::complex<double>>& vertices,
                               const std::vector<Deflation>& deflation, const ArgumentOptions& o = {},
                               int pieces = 4);

// The winding number of h around the boundary of the box [x0, x1] x [y0, y1] (counterclockwise):
// roots of det T inside minus the deflation inside (with powers). ok = false when it is not an
// integer to 0.05 (unresolved) or argument_change failed.
struct BoxCount {
  bool ok = false;
  int winding = 0;
  long evaluations = 0;
  std::string why;
};
BoxCount box_winding(const MatrixFunction& T, double x0, double x1, double y0, double y1,
                     const std::vector<Deflation>& deflation, const ArgumentOptions& o = {});

// Roots of T inside the circle |p - center| < radius by Beyn's method with `probes` probing
// vectors (at most n; at most `probes` - 1 roots are resolved: the caller asks with room to
// spare and subdivides when the rank is full) and `nodes` trapezoidal nodes. Estimates only:
// polish them by Newton's method. Eigenvectors are the columns of `vectors`.
struct ContourRoots {
  std::vector<std::complex<double>> p;
  std::vector<Eigen::VectorXcd> x;
  int rank = 0;         // numerical rank of A_0 (= roots inside, counted with multiplicity)
  bool saturated = false;  // rank = probes: there may be more roots than resolved
  long evaluations = 0;
};
ContourRoots beyn_circle(const MatrixFunction& T, std::complex<double> center, double radius,
                         int probes, int nodes = 48);

// "a+bi" with 6 significant digits, for messages.
std::string to_text(std::complex<double> p);

}  // namespace taifun::stability
