// The equations of motion in body-frame quasi-velocities nu_r = J(q) qdot_r (Kirchhoff's
// equations, the Boltzmann–Hamel form of Lagrange's), derived from the same T, V and Q as
// lagrange.h:
//   M_b nudot + C_b(nu) nu + g_b(q) - d_b(nu) = B tau,   nudot = J qddot + Jdot qdot,
// with C_b(nu) nu = [w x dT/dv ; w x dT/dw + v x dT/dv] (nu = [v; w]), g_b = J^{-T} dV/dq,
// d_b and B the damping and thrust wrenches in body components. Multiplied by J^T they give
// Lagrange's M, H, S back (J^T g_b = dV/dq):
//   M = J^T M_b J,   H = J^T (M_b Jdot qdot + C_b nu - d_b) + dV/dq,   S = J^T B.
// Written over named intermediates (rotation entries, nu, the body wrench), so that the emitted
// code computes each of them once. form_check.h proves this form equal to Lagrange's.
#pragma once

#include <ginac/ginac.h>

#include <string>
#include <vector>

#include "energies.h"
#include "generalized_forces.h"
#include "kinematics.h"
#include "lagrange.h"
#include "symbols.h"

namespace remora::gen {

/// An intermediate value: a symbol that stands for `value` in later bindings and in the outputs.
struct Binding {
  GiNaC::realsymbol symbol;
  GiNaC::ex value;
};

/// The outputs the generator emits, in terms of q, qdot (relative), qddot, tau, the parameters and
/// the bound intermediates.
struct EmittedOutputs {
  std::vector<Binding> bindings;  // in dependency order: each reads only earlier ones
  GiNaC::matrix M;                // 6x6
  GiNaC::matrix H;                // 6x1
  GiNaC::matrix S;                // 6xn
  GiNaC::matrix qddot;            // 6x1, M^{-1} (S tau - H)
  GiNaC::matrix tau_gen;          // 6x1, M qddot + H
};

/// What a deliberately wrong body-frame form leaves out (a test of the fallback of form_check.h).
enum class BodyFramePerturbation { none, drop_coriolis };

/// Kirchhoff's form of the model. The body wrenches of damping and thrust are Lagrange's Q at the
/// attitude q = 0, where J = I (they are laws of the body frame; form_check.h verifies it).
EmittedOutputs body_frame_form(const ModelSymbols& s, const Kinematics& k, const Energies& e,
                               const GeneralizedForces& f, const EquationsOfMotion& eom,
                               BodyFramePerturbation perturbation = BodyFramePerturbation::none);

}  // namespace remora::gen
