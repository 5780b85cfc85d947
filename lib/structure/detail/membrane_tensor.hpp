#pragma once
// The membrane force as a precomputed cubic tensor (membrane.hpp): the evaluation of the
// thesis' program, kept for small N where one dense product beats the transforms of the grid.
//
//   f_j = sum_m Y(j, m) q_m,  Y(j, m) = sum_{k<=l} T(j N + m, (k, l)) q_k q_l
//
// T is N^2 x N(N+1)/2: O(N^4) memory, built in O(N^2 R N^2) (R Airy functions).
#include <utility>
#include <vector>

#include "structure/membrane.hpp"

namespace taifun::structure {

class MembraneTensor final : public MembraneForce {
 public:
  explicit MembraneTensor(const MembraneSpec& s);
  MembraneEvaluation evaluation() const override { return MembraneEvaluation::Tensor; }
  void force(const Eigen::VectorXd& q, Eigen::VectorXd& f) const override;
  void jacobian_product(const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                        Eigen::VectorXd& df) const override;
  std::size_t bytes() const override;
  std::unique_ptr<MembraneForce> clone() const override {
    return std::make_unique<MembraneTensor>(*this);
  }

  const Eigen::MatrixXd& tensor() const { return T_; }                // (N*N) x pairs
  const std::vector<std::pair<int, int>>& pairs() const { return pairs_; }  // (k, l), k <= l

 private:
  // Y(j, m) at tq(j*N + m) for the pair products pq.
  void contract(const Eigen::VectorXd& pq, const Eigen::VectorXd& q, Eigen::VectorXd& out) const;

  int N_ = 0;
  Eigen::MatrixXd T_;
  std::vector<std::pair<int, int>> pairs_;
  mutable Eigen::VectorXd pq_, tq_;  // per-call work buffers
};

// The pairs (k, l), 0 <= k <= l < n, in the tensor's column order.
std::vector<std::pair<int, int>> mode_pairs(int n);

}  // namespace taifun::structure
