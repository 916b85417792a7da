// Forward dynamics qddot = M^{-1} (S tau - H) through the structure of M (equations.md §2).
//
// For this family of vehicles T = 1/2 nu^T M_b nu with nu = J(q) qdot, so M = J^T M_b J and
// M^{-1} = J^{-1} M_b^{-1} J^{-T} with J^{-1} = blockdiag(A^T, W^{-1}) analytic and M_b constant.
// The factorisation is not assumed: the generator checks numerically, at random points, that the
// Lagrange-derived M equals J^T M_b J before it emits this form, and stops otherwise.
#pragma once

#include <ginac/ginac.h>

#include "energies.h"
#include "kinematics.h"
#include "lagrange.h"

namespace remora::gen {

/// Throws std::runtime_error when M differs from J^T M_b J at any of a few random points.
void check_mass_matrix_factorisation(const ModelSymbols& s, const Kinematics& k, const Energies& e,
                                     const EquationsOfMotion& eom);

/// qddot (6x1) in terms of q, qdot (relative), tau and the parameters.
GiNaC::matrix structured_forward_dynamics(const ModelSymbols& s, const Kinematics& k,
                                          const Energies& e, const EquationsOfMotion& eom);

}  // namespace remora::gen
