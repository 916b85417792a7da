// The symbolic derivation of equations.md §2 for one vehicle, stage by stage: symbols -> kinematics
// (equations.md §1, paper eqs. 1–8) -> energies (eqs. 9–14) -> generalized forces (eqs. 15–23) ->
// Lagrange's equations (eqs. 24–25) -> forward dynamics through the structure of M; then the
// form that is emitted: Kirchhoff's body-frame form (body_frame.h) where it is proved equal to
// Lagrange's (form_check.h), Lagrange's expanded expressions elsewhere.
#pragma once

#include <ginac/ginac.h>

#include <string>
#include <vector>

#include "body_frame.h"
#include "energies.h"
#include "form_check.h"
#include "generalized_forces.h"
#include "kinematics.h"
#include "lagrange.h"
#include "remora/vehicle_file/vehicle_file.h"
#include "symbols.h"

namespace remora::gen {

/// What remora-gen emits: `factored`, the body-frame form over shared intermediates, each output
/// only where the proof holds; `expanded`, Lagrange's expressions as derived.
enum class EmittedForm { factored, expanded };

struct DerivationOptions {
  EmittedForm form = EmittedForm::factored;
  int proof_points = 4;  // exact random points of form_check.h
  BodyFramePerturbation perturbation = BodyFramePerturbation::none;  // tests of the fallback
};

struct DerivedModel {
  ModelSymbols symbols;
  Kinematics kinematics;
  Energies energies;
  GeneralizedForces forces;
  EquationsOfMotion eom;   // Lagrange's: the source of truth
  GiNaC::matrix qddot;     // structured forward dynamics of Lagrange's M, H, S (forward_dynamics.h)
  EmittedOutputs emitted;  // what the functions compute
  EmittedForm form = EmittedForm::factored;
  FormProof proof;  // of the body-frame form (factored only)
  /// One line per output emitted expanded although the factored form was asked for.
  std::vector<std::string> notes;
};

/// The whole derivation of equations.md §2 for one vehicle, the values the file marks `fixed: true`
/// folded into what is emitted. Throws std::runtime_error when the Lagrange-derived M does not
/// factor as J^T M_b J (forward_dynamics.h).
DerivedModel derive_model(const VehicleDescription& vehicle,
                          const DerivationOptions& options = DerivationOptions{});

}  // namespace remora::gen
