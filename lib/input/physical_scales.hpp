#pragma once
// The scales that turn the non-dimensional results into SI values (docs/units.md), from a
// dimensioned case (Dimensioned values = .true.): with h the thickness, a, b the edges, D the
// bending stiffness, m = rho_m h the mass per area, rho the fluid density,
//   w [m] = (w/h) h,   x [m] = xi a,   y [m] = eta b,   t [s] = tau t0,  t0 = sqrt(m a^4 / D)
//   omega [rad/s] = omega_tau / t0,   f [Hz] = omega_tau / (2 pi t0)
//   q [Pa] = lambda D / (2 a^3),       U [m/s] = sqrt(2 q / rho) = sqrt(lambda D / (rho a^3))
//   p_load [Pa] = P D h / a^4.
#include <string>

namespace taifun::input {

struct PhysicalScales {
  bool available = false;        // the case is dimensioned
  double thickness = 0;          // h [m]
  double edge_a = 0;             // a [m]
  double edge_b = 0;             // b [m] (0 for the 2-D panel: no width)
  double time_scale = 0;         // t0 [s per unit tau]
  double bending_stiffness = 0;  // D [N m]
  double mass_per_area = 0;      // m [kg/m^2]
  double fluid_density = 0;      // rho [kg/m^3]
  double speed_of_sound = 0;     // c [m/s]

  double meters(double w_over_h) const { return w_over_h * thickness; }
  double seconds(double tau) const { return tau * time_scale; }
  double hertz(double omega_tau) const;          // omega / (2 pi t0)
  double dynamic_pressure(double lambda) const;  // lambda D / (2 a^3) [Pa]
  double flow_speed(double lambda) const;        // sqrt(lambda D / (rho a^3)) [m/s]
  double lambda_of(double q) const;              // 2 q a^3 / D [-]
  double mu_of(double rho) const;                // rho a / m [-]
};

struct Configuration;  // input/config.hpp

// --units: 'auto' (SI beside the non-dimensional values when the case is dimensioned), 'si'
// (required: Error(Usage) naming --units when the case is not dimensioned), 'nondimensional'
// (none). Returns the scales to use (available = false: no SI values). Error(Usage) for another
// word.
PhysicalScales scales_for_units(const Configuration& c, const std::string& units);

}  // namespace taifun::input
