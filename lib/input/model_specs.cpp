#include "input/model_specs.hpp"

#include "aero/potential_flow.hpp"

namespace taifun::input {

structure::PlateSpec plate_spec(const Case& c) {
  structure::PlateSpec s;
  s.edges = c.bc;
  s.aspect_ratio = c.aspect_ratio;
  s.modes_x = c.modes_x;
  s.modes_y = c.modes_y;
  s.poisson = c.poisson;
  s.nonlinear = c.nonlinear;
  s.immovable_edges = c.zero_edge_displacement;
  s.prestress_x = c.prestress_x;
  s.prestress_y = c.prestress_y;
  // Both pressure inputs are uniform loads P = dp a^4/(D h), positive in +w.
  s.pressure = c.static_pressure + c.cavity_pressure;
  s.damping = c.structural_damping;
  return s;
}

aero::AdmittanceSpec admittance_spec(const Case& c) {
  aero::AdmittanceSpec s;
  s.mach = c.mach;
  s.aspect_ratio = c.aspect_ratio;
  s.edges = c.bc;
  s.modes_x = c.modes_x;
  s.modes_y = c.modes_y;
  s.ds = c.admittance.set_ds ? c.admittance.ds
                             : aero::aerodynamic_step(c.dtau, {c.mach, c.lambda, c.mu});
  s.nsteps = c.admittance.set_nsteps ? c.admittance.nsteps : 0;
  return s;
}

aero::PistonOptions piston_options(const Case& c) {
  aero::PistonOptions o;
  o.theory = c.piston_theory == PistonTheory::Supersonic   ? aero::PistonTheory::Supersonic
             : c.piston_theory == PistonTheory::ThirdOrder ? aero::PistonTheory::ThirdOrder
                                                           : aero::PistonTheory::Classical;
  o.gamma = c.piston_gamma;
  o.thickness_ratio = c.thickness_ratio;
  return o;
}

}  // namespace taifun::input
