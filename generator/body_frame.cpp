#include "body_frame.h"

namespace remora::gen {

using GiNaC::ex;
using GiNaC::matrix;

namespace {

// Collects the intermediates: a value that is a number stays inline, any other gets a symbol.
class Intermediates {
 public:
  explicit Intermediates(std::vector<Binding>* out) : out_(out) {}
  ex operator()(const std::string& name, const ex& value) {
    if (GiNaC::is_a<GiNaC::numeric>(value)) return value;
    const GiNaC::realsymbol symbol("bf_" + name);
    out_->push_back({symbol, value});
    return symbol;
  }
  matrix vector(const std::string& name, const matrix& values) {
    matrix v(values.rows(), 1);
    for (unsigned i = 0; i < values.rows(); ++i)
      v(i, 0) = (*this)(name + "_" + std::to_string(i), values(i, 0));
    return v;
  }

 private:
  std::vector<Binding>* out_;
};

matrix cross(const matrix& a, const matrix& b) {
  return vector3(a(1, 0) * b(2, 0) - a(2, 0) * b(1, 0), a(2, 0) * b(0, 0) - a(0, 0) * b(2, 0),
                 a(0, 0) * b(1, 0) - a(1, 0) * b(0, 0));
}

matrix head(const matrix& v6) { return vector3(v6(0, 0), v6(1, 0), v6(2, 0)); }
matrix tail(const matrix& v6) { return vector3(v6(3, 0), v6(4, 0), v6(5, 0)); }
matrix stack(const matrix& a, const matrix& b) {
  return column({a(0, 0), a(1, 0), a(2, 0), b(0, 0), b(1, 0), b(2, 0)});
}

}  // namespace

EmittedOutputs body_frame_form(const ModelSymbols& s, const Kinematics& k, const Energies& e,
                               const GeneralizedForces& f, const EquationsOfMotion& eom,
                               BodyFramePerturbation perturbation) {
  EmittedOutputs out;
  Intermediates bind(&out.bindings);

  // The rotation entries, once: A (world to body), W (Euler rates to body rates, eq. 4), W^{-1}.
  matrix A(3, 3), W(3, 3), W_inv(3, 3);
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 3; ++j) {
      const std::string ij = std::to_string(i) + std::to_string(j);
      A(i, j) = bind("A_" + ij, k.A(i, j));
      W(i, j) = bind("W_" + ij, k.W(i, j));
      W_inv(i, j) = bind("W_inv_" + ij, k.W_inv(i, j));
    }
  const matrix J = block_diagonal(A, W);                        // nu = J qdot (eqs. 4, 7)
  const matrix J_inv = block_diagonal(A.transpose(), W_inv);    // qdot = J^{-1} nu
  const matrix J_inv_T = block_diagonal(A, W_inv.transpose());  // J^{-T}

  matrix qdot(6, 1), qddot(6, 1), tau(static_cast<unsigned>(s.tau.size()), 1);
  for (unsigned i = 0; i < 6; ++i) {
    qdot(i, 0) = s.qdot[i];
    qddot(i, 0) = s.qddot[i];
  }
  for (std::size_t i = 0; i < s.tau.size(); ++i) tau(static_cast<unsigned>(i), 0) = s.tau[i];

  // Body velocities relative to the water (equations.md §3): nu_r = J qdot_r.
  const matrix nu = bind.vector("nu", J.mul(qdot));
  const matrix v = head(nu), w = tail(nu);

  // Jdot qdot: the translational block by Poisson's equation Adot = -[w]x A, so Adot rdot =
  // -w x v; the rotational block by the chain rule on W(theta, psi).
  matrix Wdot_rates(3, 1);
  for (unsigned i = 0; i < 3; ++i) {
    ex sum = 0;
    for (unsigned j = 0; j < 3; ++j) sum += time_derivative(k.W(i, j), s) * s.qdot[3 + j];
    Wdot_rates(i, 0) = sum;
  }
  const matrix Jdot_qdot = stack(cross(w, v).mul_scalar(-1), bind.vector("Wdot_rates", Wdot_rates));

  // Kirchhoff's equations (the Boltzmann–Hamel form of eqs. 24–25 for a body in a fluid): with
  // the momenta dT/dv and dT/dw of eq. (11) in body velocities, C_b(nu) nu =
  // [w x dT/dv ; w x dT/dw + v x dT/dv].
  GiNaC::exmap to_nu;
  for (unsigned i = 0; i < 6; ++i) to_nu[e.nu[i]] = nu(i, 0);
  matrix momentum(6, 1);
  for (unsigned i = 0; i < 6; ++i) momentum(i, 0) = e.T_body.diff(e.nu[i]).subs(to_nu);
  const matrix p_v = head(momentum), p_w = tail(momentum);
  matrix coriolis = stack(cross(w, p_v), cross(w, p_w).add(cross(v, p_v)));
  if (perturbation == BodyFramePerturbation::drop_coriolis) coriolis = matrix(6, 1);

  // The body wrenches of the body-frame force laws are Lagrange's generalized forces at q = 0,
  // where J = I and qdot = nu: damping d_b(nu) (eqs. 19–21) and the thrust matrix B (eqs. 15–18).
  GiNaC::exmap at_identity;
  for (unsigned i = 0; i < 6; ++i) {
    at_identity[s.q[i]] = 0;
    at_identity[s.qdot[i]] = nu(i, 0);
  }
  const matrix damping = GiNaC::ex_to<matrix>(f.damping.subs(at_identity));
  const matrix B = GiNaC::ex_to<matrix>(eom.S.subs(at_identity));

  // Gravity and buoyancy (eqs. 12–14): Lagrange's dV/dq itself where the equations are in q
  // (J^T g_b = dV/dq), and in body components g_b = J^{-T} dV/dq where they are in nu.
  matrix dV(6, 1);
  for (unsigned i = 0; i < 6; ++i) dV(i, 0) = e.V.diff(s.q[i]);
  const matrix gravity_body = J_inv_T.mul(dV);

  // The velocity terms of the body wrench: C_b nu - d_b.
  const matrix rest = bind.vector("w", coriolis.sub(damping));
  const matrix& M_b = e.M_body;

  out.M = J.transpose().mul(M_b).mul(J);
  out.S = J.transpose().mul(B);
  out.H = J.transpose().mul(bind.vector("h", M_b.mul(Jdot_qdot).add(rest))).add(dV);
  const matrix nudot = bind.vector("nudot", J.mul(qddot).add(Jdot_qdot));
  out.tau_gen = J.transpose().mul(bind.vector("f", M_b.mul(nudot).add(rest))).add(dV);
  // Forward dynamics: nudot = M_b^{-1} (B tau - rest - g_b), qddot = J^{-1} (nudot - Jdot qdot).
  const matrix wrench = bind.vector("u", B.mul(tau).sub(rest).sub(gravity_body));
  const matrix nudot_free = M_b.inverse().mul(wrench);
  out.qddot = J_inv.mul(bind.vector("a", nudot_free.sub(Jdot_qdot)));
  return out;
}

}  // namespace remora::gen
