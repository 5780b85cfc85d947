#include <cmath>

#include "aero/aero_model.hpp"
#include "structure/plate.hpp"

namespace taifun::aero {

namespace {

class NoAero final : public AeroModel {
 public:
  explicit NoAero(int n) : n_(n) {}
  std::string name() const override { return "none"; }
  void init(const FlowState& flow, double, const Eigen::VectorXd&,
            const Eigen::VectorXd&) override {
    flow_ = flow;
  }
  void set_flow(const FlowState& flow) override { flow_ = flow; }
  const FlowState& flow() const override { return flow_; }
  void force(double, const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::VectorXd& f) override {
    f.setZero(n_);
  }
  void commit(double, const Eigen::VectorXd&, const Eigen::VectorXd&) override {}
  void linearization(Eigen::MatrixXd& Ks, Eigen::MatrixXd& Cs) const override {
    Ks = Eigen::MatrixXd::Zero(n_, n_);
    Cs = Eigen::MatrixXd::Zero(n_, n_);
  }

 private:
  int n_;
  FlowState flow_;
};

class Piston final : public AeroModel {
 public:
  explicit Piston(const structure::PlateModel& plate) : S_(plate.slope()), D_(plate.mass()) {}
  std::string name() const override { return "piston"; }
  void init(const FlowState& flow, double, const Eigen::VectorXd&,
            const Eigen::VectorXd&) override {
    set_flow(flow);
  }
  void set_flow(const FlowState& flow) override {
    flow_ = flow;
    // lambda/M and (lambda/M) sqrt(mu/lambda) = sqrt(lambda mu)/M (finite at lambda = 0).
    ks_ = flow.lambda / flow.mach;
    cs_ = std::sqrt(flow.lambda * flow.mu) / flow.mach;
    Ks_ = ks_ * S_;
    Cs_ = cs_ * D_;
  }
  const FlowState& flow() const override { return flow_; }
  void force(double, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
             Eigen::VectorXd& f) override {
    f.noalias() = Ks_ * q;
    f.noalias() += Cs_ * qdot;
  }
  void commit(double, const Eigen::VectorXd&, const Eigen::VectorXd&) override {}
  void linearization(Eigen::MatrixXd& Ks, Eigen::MatrixXd& Cs) const override {
    Ks = Ks_;
    Cs = Cs_;
  }

 private:
  Eigen::MatrixXd S_, D_, Ks_, Cs_;
  double ks_ = 0, cs_ = 0;
  FlowState flow_;
};

}  // namespace

std::unique_ptr<AeroModel> make_no_aero(const structure::PlateModel& plate) {
  return std::make_unique<NoAero>(plate.size());
}

std::unique_ptr<AeroModel> make_piston(const structure::PlateModel& plate) {
  return std::make_unique<Piston>(plate);
}

}  // namespace taifun::aero
