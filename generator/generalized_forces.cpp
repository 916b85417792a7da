#include "generalized_forces.h"

namespace remora::gen {

using GiNaC::ex;
using GiNaC::matrix;

matrix generalized_force_at_point(const ModelSymbols& s, const Kinematics& k, const matrix& b_b,
                                  const matrix& F_b) {
  // Virtual power F . v_point is the same in any frame; in body components the velocity of the
  // body point b is v_b + omega x b (the body-frame form of r_dot + d/dt(A^T b)), so
  // Q_j = d(v_b + omega x b)/d(qdot_j) . F_b. tests/ check this against J^T [F; b x F].
  const matrix& w = k.omega;
  const matrix v_point = k.v_b.add(vector3(w(1, 0) * b_b(2, 0) - w(2, 0) * b_b(1, 0),
                                           w(2, 0) * b_b(0, 0) - w(0, 0) * b_b(2, 0),
                                           w(0, 0) * b_b(1, 0) - w(1, 0) * b_b(0, 0)));
  matrix Q(6, 1);
  for (unsigned j = 0; j < 6; ++j) {
    ex Qj = 0;
    for (unsigned i = 0; i < 3; ++i) Qj += v_point(i, 0).diff(s.qdot[j]) * F_b(i, 0);
    Q(j, 0) = Qj;
  }
  return Q;
}

matrix generalized_moment(const ModelSymbols& s, const Kinematics& k, const matrix& M_b) {
  matrix Q(6, 1);
  for (unsigned j = 0; j < 6; ++j) {
    ex Qj = 0;
    for (unsigned i = 0; i < 3; ++i) Qj += k.omega(i, 0).diff(s.qdot[j]) * M_b(i, 0);
    Q(j, 0) = Qj;
  }
  return Q;
}

GeneralizedForces make_generalized_forces(const ModelSymbols& s, const Kinematics& k) {
  GeneralizedForces f{matrix(6, 1), {}, matrix(6, 1)};

  // Thrusters (eqs. 15–18, generalised to any position and 3-D direction): thruster i pushes
  // with tau_i along its unit direction d_i at its position b_i.
  const std::size_t n = s.tau.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::string prefix = s.thruster_names[i] + "_";
    const matrix b =
        vector3(s.param(prefix + "b_x"), s.param(prefix + "b_y"), s.param(prefix + "b_z"));
    const matrix d =
        vector3(s.param(prefix + "d_x"), s.param(prefix + "d_y"), s.param(prefix + "d_z"));
    const matrix F = d.mul_scalar(s.tau[i]);
    f.thrusters.push_back(generalized_force_at_point(s, k, b, F));
  }
  // One sum per row, built once (adding matrix by matrix would rebuild each row n times).
  for (unsigned row = 0; row < 6; ++row) {
    GiNaC::exvector terms;
    terms.reserve(n);
    for (const matrix& Q : f.thrusters) terms.push_back(Q(row, 0));
    f.thrust(row, 0) = GiNaC::add(terms);
  }

  // Damping (eq. 19) on the relative body velocity nu_r = J qdot_r (equations.md §3): the velocity
  // symbols stand for qdot_r wherever damping is evaluated.
  const char* linear[6] = {"X_u", "Y_v", "Z_w", "K_p", "M_q", "N_r"};
  const char* quadratic[6] = {"X_uu", "Y_vv", "Z_ww", "K_pp", "M_qq", "N_rr"};
  std::array<ex, 6> nu_r;
  for (unsigned i = 0; i < 3; ++i) {
    nu_r[i] = k.v_b(i, 0);
    nu_r[3 + i] = k.omega(i, 0);
  }
  std::array<ex, 6> D;
  for (unsigned i = 0; i < 6; ++i)
    D[i] = -s.param(quadratic[i]) * GiNaC::abs(nu_r[i]) * nu_r[i] - s.param(linear[i]) * nu_r[i];
  const matrix F_D = vector3(D[0], D[1], D[2]);  // eq. (20), at the CM
  const matrix M_D = vector3(D[3], D[4], D[5]);  // eq. (21)
  const matrix origin = vector3(0, 0, 0);
  f.damping = generalized_force_at_point(s, k, origin, F_D).add(generalized_moment(s, k, M_D));
  return f;
}

}  // namespace remora::gen
