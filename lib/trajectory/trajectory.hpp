#pragma once
// Time-variable flow along a trajectory (thesis 4.2, appendix C): a table (tau, M, lambda)
// read from a trajectory file and interpolated at every step, linearly (eq. 4.2) or by
// Lagrange polynomials (eq. 4.3).
#include <string>
#include <string_view>
#include <vector>

namespace taifun::trajectory {

struct Trajectory {
  std::string file;
  std::vector<double> tau, mach, lambda;
  std::vector<int> line;  // file line of each row
};

// Parses the table: lines before `first_data_line` (1-based) are header and comment lines;
// from there on every non-blank line holds tau, M and lambda (blank or tab separated; more
// columns are ignored). A malformed line, tau not strictly increasing or fewer than two rows
// is an Error(Input) naming file and line.
Trajectory parse(std::string_view text, const std::string& file, int first_data_line);
Trajectory read(const std::string& path, int first_data_line);

enum class Interpolation { Linear, Lagrange };

// Nodes of the Lagrange interpolation (cubic through the 4 nearest rows).
inline constexpr int kLagrangeNodes = 4;

// M and lambda at tau; outside the table the end values are held.
struct Point {
  double mach, lambda;
};
Point at(const Trajectory& t, double tau, Interpolation kind);

}  // namespace taifun::trajectory
