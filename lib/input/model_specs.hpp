#pragma once
// What a validated case asks of the models below it: the plate (structure), the admittance
// table (aero/potential) and the piston theory form (aero). Plain mappings of Case fields, used
// by the time marching (integrate) and the linear stability analysis (stability) alike, so they
// live here, below both.
#include "aero/aero_model.hpp"
#include "aero/potential/admittance.hpp"
#include "input/case.hpp"
#include "structure/plate.hpp"

namespace taifun::input {

// The structural description of a case (edge conditions, modes, loads, membrane model).
structure::PlateSpec plate_spec(const Case& c);

// The admittance table a potential-flow case asks for: its Mach number, aspect ratio, edges,
// modes, and ds = Delta s (Set delta s) or the run's own ds = dtau sqrt(lambda/mu) (eq. 4.1),
// length Number of time steps (Set nr. of time steps) or up to s_max.
aero::AdmittanceSpec admittance_spec(const Case& c);

// The piston theory form of the case (`Piston theory`, docs/piston.md).
aero::PistonOptions piston_options(const Case& c);

}  // namespace taifun::input
