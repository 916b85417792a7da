#include "energies.h"

namespace remora::gen {

using GiNaC::ex;
using GiNaC::matrix;

namespace {

// Rigid-body and added-mass kinetic energy of eq. (11) in body velocities v_b (linear) and
// omega (angular); r_dot2 is |r_dot|^2, the rigid-body translational term.
ex kinetic(const ModelSymbols& s, const ex& r_dot2, const matrix& v_b, const matrix& omega) {
  const ex m = s.param("m");
  const std::array<ex, 3> m_a = {s.param("m_ax"), s.param("m_ay"), s.param("m_az")};
  // total inertia J_cm + J_a, paper eq. (9)–(10)
  const std::array<ex, 3> J = {s.param("J_xx") + s.param("J_xx_a"),
                               s.param("J_yy") + s.param("J_yy_a"),
                               s.param("J_zz") + s.param("J_zz_a")};
  ex T = m * r_dot2;
  for (unsigned i = 0; i < 3; ++i) {
    T += m_a[i] * v_b(i, 0) * v_b(i, 0);
    T += J[i] * omega(i, 0) * omega(i, 0);
  }
  return T / 2;
}

}  // namespace

Energies make_energies(const ModelSymbols& s, const Kinematics& k) {
  Energies e;
  const ex r_dot2 =
      k.r_dot(0, 0) * k.r_dot(0, 0) + k.r_dot(1, 0) * k.r_dot(1, 0) + k.r_dot(2, 0) * k.r_dot(2, 0);
  e.T = kinetic(s, r_dot2, k.v_b, k.omega);

  // V_g = -m g z (eq. 12, NED: gravity along +z); V_b = rho Vol g (z + (A^T r_B)_z) (eq. 14).
  const ex g = s.param("g");
  const matrix r_B = vector3(s.param("r_B_x"), s.param("r_B_y"), s.param("r_B_z"));
  const matrix r_B_w = k.A.transpose().mul(r_B);
  const ex z = s.q[2];
  e.V = -s.param("m") * g * z + s.param("rho") * s.param("volume") * g * (z + r_B_w(2, 0));

  const char* names[6] = {"u", "v", "w", "p", "q", "r"};
  for (int i = 0; i < 6; ++i) e.nu[i] = GiNaC::realsymbol(std::string("nu_") + names[i]);
  const matrix v_b = vector3(e.nu[0], e.nu[1], e.nu[2]);
  const matrix omega = vector3(e.nu[3], e.nu[4], e.nu[5]);
  // |r_dot|^2 = |A r_dot|^2 since A is orthonormal.
  const ex v2 = e.nu[0] * e.nu[0] + e.nu[1] * e.nu[1] + e.nu[2] * e.nu[2];
  e.T_body = kinetic(s, v2, v_b, omega);
  e.M_body = matrix(6, 6);
  for (unsigned i = 0; i < 6; ++i)
    for (unsigned j = 0; j < 6; ++j) e.M_body(i, j) = e.T_body.diff(e.nu[i]).diff(e.nu[j]);
  return e;
}

}  // namespace remora::gen
