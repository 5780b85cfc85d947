#pragma once
// The time-history file of taifun-run (layout: schemas/history.json). Series grow as the run
// proceeds, so a run that stops early (divergence, error) keeps everything written so far.
#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "aero/potential/admittance.hpp"
#include "h5/hdf5.hpp"

namespace taifun::input {
struct Configuration;
struct Provenance;
}  // namespace taifun::input

namespace taifun::io {

inline constexpr int kHistorySchemaVersion = 1;

struct HistoryLayout {
  std::vector<double> x;            // xi of the plot points (eta = 1/2)
  std::vector<int> mode_m, mode_n;  // streamwise / spanwise index of each mode
  bool participation = false;       // modal participation series
  bool flow = false;                // mach[time], lambda[time] (time-variable flow)
  bool flow_mu = false;             // and mu[time] (trajectories with densities)
  int deflate = 4;                  // gzip level of the series (0 = none)
  // SI series beside the non-dimensional ones (input/physical_scales.hpp): time_s[time] =
  // time_offset + tau time_scale when time_scale > 0 (a dimensioned case, or a dimensional
  // trajectory: the offset is its first row's t), w_m[time, x] = w/h thickness when
  // thickness > 0 (a dimensioned case).
  double time_scale = 0, time_offset = 0;  // [s per unit tau], [s]
  double thickness = 0;                    // h [m]
};

class HistoryWriter {
 public:
  HistoryWriter(const Group& root, const HistoryLayout& layout);
  // One accepted state. `participation` is required when the layout asks for it;
  // mach/lambda only matter when layout.flow, mu when layout.flow_mu.
  void append(double tau, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
              const Eigen::VectorXd& w, const Eigen::VectorXd& wdot,
              const Eigen::VectorXd* participation = nullptr, double mach = 0.0,
              double lambda = 0.0, double mu = 0.0);
  std::uint64_t rows() const { return time_.rows(); }
  void close();

 private:
  HistoryLayout layout_;
  AppendableDataset time_, q_, qdot_, w_, wdot_, part_, mach_, lambda_, mu_, time_s_, w_m_;
  Eigen::VectorXd wm_;
};

// The Galerkin model of a run, as /model records it (integrate::run_case fills it in).
struct ModelRecord {
  std::string edges;              // modes::to_string of the edge condition
  double stiffness_x = 0;         // elastic edges: k_x = K_r a / D, k_y = K_r b / D (0: none)
  double stiffness_y = 0;
  std::string aerodynamic_model;  // aero::AeroModel::name()
  // The structural model's word (structure::to_string) and its parameters (name, value) from
  // its descriptor (structure::ModelDescriptor::parameters).
  std::string structural_model;
  std::vector<std::pair<std::string, double>> structural_parameters;
  int adams_bashforth_order = 0;
  std::string integration_method;  // integrate::to_string(Method)
  double divergence_bound = 0;
  double dtau = 0;  // the run's Delta tau (the one Delta tau = 'auto' chose)
  // Potential flow along a trajectory (empty: none): the Mach nodes of the tables, their s-grid
  // spacing and the order option of the Mach expansion.
  std::vector<double> trajectory_mach_nodes;
  double trajectory_grid_ds = 0;
  int trajectory_moment_order = 0;
  std::vector<double> natural_frequency;  // omega per unit tau, ascending (over `mode`)
  // For structural_model 'laminate': its stiffnesses over D11 (order 11, 12, 22, 66, 16, 26: D_ij/D11 and A_ij h^2/D11, the latter empty when not
  // given) and, with a ply stack, the stack (bottom to top) and its SI A, B, D (row-major 3 x 3).
  std::vector<double> bending_ratios, inplane_ratios;
  std::vector<double> laminate_a, laminate_b, laminate_d;  // [N/m], [N], [N m]
  double laminate_thickness = 0, laminate_mass_per_area = 0;  // [m], [kg/m^2]
  std::vector<std::int64_t> ply_material;                     // 1-based
  std::vector<double> ply_angle, ply_thickness;               // [deg], [m]
  std::vector<double> material_table;  // per material E1, E2, G12 [Pa], nu12, rho, alpha1, alpha2
  // A trajectory's first time as written (t [s] or tau; Trajectory::start) when it is not 0:
  // the run's tau = 0 (attribute trajectory_start, units trajectory_start_units).
  bool has_trajectory_start = false;
  double trajectory_start = 0;
  bool trajectory_start_in_seconds = false;  // a dimensional table (else tau)
  // "Plot B": the cubic membrane tensor f_j = sum_{m, pair} T[j*N+m, pair] q_m q_k q_l and its
  // mode pairs (k <= l, 1-based); 0 rows: not written.
  RowMatrix membrane_tensor;
  std::vector<std::int64_t> pair_k, pair_l;
};

// Writes the group /model of a history (after HistoryWriter made the `mode` scale).
void write_model(const Group& root, const ModelRecord& model);

// "Plot adm. fcn.": the admittance table a run used, as the group /admittance
// (io/admittance_file.hpp, computed with `acc`).
void write_used_admittance(const Group& root, const aero::AdmittanceTable& table,
                           const aero::AccuracyOptions& acc);

// Parameters of the run: /input (every identifier with value, source and line as JSON, typed
// attributes, the raw input text) and /derived (values derived from dimensioned input).
void write_case_metadata(const Group& root, const input::Provenance& provenance,
                         const input::Configuration& c);

// Final state of the run: root attributes status, status_message, steps, tau_end.
void write_run_status(const Group& root, std::string_view status, std::string_view message,
                      std::uint64_t steps, double tau_end);

}  // namespace taifun::io
