// Generalized non-conservative forces by virtual power (equations.md §2, paper eqs. 15–23).
//
// A force F (body components) applied at body point b contributes Q = (d v_b / d qdot)^T (A^T F),
// v_b the world velocity of that point (Kane's partial velocities); a body moment M contributes
// Q = (d omega / d qdot)^T M. The power is evaluated in body components (frame-independent).
#pragma once

#include <ginac/ginac.h>

#include <vector>

#include "kinematics.h"
#include "symbols.h"

namespace remora::gen {

struct GeneralizedForces {
  GiNaC::matrix thrust;  // 6x1, linear in tau (paper eq. 22): the sum of thrusters' columns
  std::vector<GiNaC::matrix> thrusters;  // 6x1 each: thruster j's term, linear in tau_j alone
  GiNaC::matrix damping;  // 6x1, from the body damping of eq. (19) at relative velocity (eq. 23)
};

/// Q of a body force F_b applied at body point b_b.
GiNaC::matrix generalized_force_at_point(const ModelSymbols& s, const Kinematics& k,
                                         const GiNaC::matrix& b_b, const GiNaC::matrix& F_b);
/// Q of a body moment M_b.
GiNaC::matrix generalized_moment(const ModelSymbols& s, const Kinematics& k,
                                 const GiNaC::matrix& M_b);

GeneralizedForces make_generalized_forces(const ModelSymbols& s, const Kinematics& k);

}  // namespace remora::gen
