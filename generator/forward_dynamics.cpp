#include "forward_dynamics.h"

#include <cmath>
#include <random>
#include <stdexcept>

namespace remora::gen {

using GiNaC::ex;
using GiNaC::matrix;

namespace {

double to_double(const ex& e) {
  const ex v = GiNaC::evalf(e);
  if (!GiNaC::is_a<GiNaC::numeric>(v)) throw std::logic_error("not numeric after substitution");
  return GiNaC::ex_to<GiNaC::numeric>(v).to_double();
}

}  // namespace

void check_mass_matrix_factorisation(const ModelSymbols& s, const Kinematics& k, const Energies& e,
                                     const EquationsOfMotion& eom) {
  const matrix J = block_diagonal(k.A, k.W);
  const matrix JtMbJ = J.transpose().mul(e.M_body).mul(J);
  std::mt19937_64 rng(20191204);
  std::uniform_real_distribution<double> angle(-1.2, 1.2), positive(0.5, 2.0);
  for (int trial = 0; trial < 3; ++trial) {
    GiNaC::exmap point;
    for (int i = 0; i < 6; ++i) point[s.q[i]] = angle(rng);
    for (const auto& p : s.params) point[p] = positive(rng);
    for (unsigned i = 0; i < 6; ++i)
      for (unsigned j = 0; j < 6; ++j) {
        const double lagrange = to_double(eom.M(i, j).subs(point));
        const double factored = to_double(JtMbJ(i, j).subs(point));
        if (std::abs(lagrange - factored) > 1e-10 * (1.0 + std::abs(lagrange)))
          throw std::runtime_error("the mass matrix does not factor as J^T M_b J (entry " +
                                   std::to_string(i) + "," + std::to_string(j) +
                                   "): structured forward dynamics does not apply");
      }
  }
}

matrix structured_forward_dynamics(const ModelSymbols& s, const Kinematics& k, const Energies& e,
                                   const EquationsOfMotion& eom) {
  matrix tau(static_cast<unsigned>(s.tau.size()), 1);
  for (std::size_t i = 0; i < s.tau.size(); ++i) tau(static_cast<unsigned>(i), 0) = s.tau[i];
  const matrix f = eom.S.mul(tau).sub(eom.H);                       // S tau - H
  const matrix J_inv_T = block_diagonal(k.A, k.W_inv.transpose());  // (J^{-1})^T
  const matrix J_inv = block_diagonal(k.A.transpose(), k.W_inv);    // J^{-1}
  const matrix M_b_inv = e.M_body.inverse();
  return J_inv.mul(M_b_inv.mul(J_inv_T.mul(f)));
}

}  // namespace remora::gen
