#pragma once
// The aerodynamic models a case can choose (`Aerodynamic model`): the one enumeration of them.
#include <array>
#include <string_view>

namespace taifun::aero {

enum class ModelKind {
  None,      // no aerodynamic load
  Piston,    // piston theory (aero/aero_model.hpp: make_piston, three forms)
  Potential  // linearized potential flow (aero/potential_flow.hpp, the admittance kernels)
};

// Every value, in the order of the input's `Aerodynamic model` words.
inline constexpr std::array<ModelKind, 3> kModelKinds = {ModelKind::Potential, ModelKind::Piston,
                                                          ModelKind::None};

// "none", "piston", "potential": the input's words. No default branch (-Wswitch).
constexpr std::string_view to_string(ModelKind kind) {
  switch (kind) {
    case ModelKind::None:
      return "none";
    case ModelKind::Piston:
      return "piston";
    case ModelKind::Potential:
      return "potential";
  }
  return {};
}

}  // namespace taifun::aero
