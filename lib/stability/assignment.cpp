#include "stability/assignment.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace taifun::stability {

// The shortest augmenting path form of the Hungarian method with row and column potentials u,
// v (reduced costs c(i, j) - u(i) - v(j) >= 0 on every edge, 0 on the matched ones): one row
// added at a time, Dijkstra over the columns.
std::vector<int> min_cost_assignment(const Eigen::MatrixXd& cost) {
  const int n = static_cast<int>(cost.rows()), m = static_cast<int>(cost.cols());
  if (n > m)
    throw Error(ErrorKind::Internal, "min_cost_assignment",
                fmt::format("{} rows for {} columns", n, m));
  if (!cost.allFinite()) throw Error(ErrorKind::Internal, "min_cost_assignment", "cost not finite");
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // 1-based as in the textbook form; column 0 is the virtual start.
  std::vector<double> u(n + 1, 0.0), v(m + 1, 0.0);
  std::vector<int> p(m + 1, 0), way(m + 1, 0);  // p[j]: row matched to column j
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(m + 1, kInf);
    std::vector<bool> used(m + 1, false);
    do {
      used[j0] = true;
      const int i0 = p[j0];
      double delta = kInf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = cost(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) minv[j] = cur, way[j] = j0;
        if (minv[j] < delta) delta = minv[j], j1 = j;
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> column(n, -1);
  for (int j = 1; j <= m; ++j)
    if (p[j] > 0) column[p[j] - 1] = j - 1;
  return column;
}

}  // namespace taifun::stability
