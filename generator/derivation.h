// The symbolic derivation of spec §2 for one vehicle, stage by stage: symbols -> kinematics
// (spec §1, paper eqs. 1–8) -> energies (eqs. 9–14) -> generalized forces (eqs. 15–23) ->
// Lagrange's equations (eqs. 24–25) -> forward dynamics through the structure of M.
#pragma once

#include <ginac/ginac.h>

#include "energies.h"
#include "generalized_forces.h"
#include "kinematics.h"
#include "lagrange.h"
#include "remora/vehicle_file/vehicle_file.h"
#include "symbols.h"

namespace remora::gen {

struct DerivedModel {
  ModelSymbols symbols;
  Kinematics kinematics;
  Energies energies;
  GeneralizedForces forces;
  EquationsOfMotion eom;
  GiNaC::matrix qddot;  // structured forward dynamics (forward_dynamics.h)
};

/// The whole derivation of spec §2 for one vehicle, the values the file marks `fixed: true`
/// folded into M, H, S, qddot, T and V. Throws std::runtime_error when the Lagrange-derived M
/// does not factor as J^T M_b J (forward_dynamics.h).
DerivedModel derive_model(const VehicleDescription& vehicle);

}  // namespace remora::gen
