#pragma once
// The assignment problem (Kuhn-Munkres, the Hungarian method with potentials): each row gets a
// distinct column so that the sum of the chosen costs is smallest. Branch labels of root loci
// use it on the MAC matrix of two root sets (stability/certified.hpp): the labels follow the
// eigenvectors, so two branches whose frequencies cross keep their labels, and the roots of a
// degenerate pair get two different labels.
#include <Eigen/Core>
#include <vector>

namespace taifun::stability {

// cost: rows x cols with rows <= cols, finite entries. Returns the column of each row (distinct
// columns), minimizing the sum of cost(i, column[i]). O(rows^2 cols).
std::vector<int> min_cost_assignment(const Eigen::MatrixXd& cost);

}  // namespace taifun::stability
