#include "lagrange.h"

#include <stdexcept>

namespace remora::gen {

using GiNaC::ex;
using GiNaC::matrix;

namespace {

// Whether any symbol of `e` is one of `symbols` (one pass, whatever the number of symbols).
bool holds_any(const ex& e, const GiNaC::exset& symbols) {
  for (auto it = e.preorder_begin(); it != e.preorder_end(); ++it)
    if (GiNaC::is_a<GiNaC::symbol>(*it) && symbols.count(*it) != 0) return true;
  return false;
}

}  // namespace

EquationsOfMotion derive_equations_of_motion(const ModelSymbols& s, const Energies& e,
                                             const GeneralizedForces& f) {
  const std::size_t n = s.tau.size();
  EquationsOfMotion eom{matrix(6, 6), matrix(6, 1), matrix(6, static_cast<unsigned>(n))};
  for (unsigned i = 0; i < 6; ++i) {
    const ex p_i = e.T.diff(s.qdot[i]);  // generalized momentum dT/dqdot_i
    ex H_i = 0;
    for (unsigned j = 0; j < 6; ++j) {
      eom.M(i, j) = p_i.diff(s.qdot[j]);
      H_i += p_i.diff(s.q[j]) * s.qdot[j];
    }
    H_i += -e.T.diff(s.q[i]) + e.V.diff(s.q[i]) - f.damping(i, 0);
    eom.H(i, 0) = H_i;
  }
  // S = dQ_thrust/dtau column by column: thruster j's term Q_j is the only one holding tau_j,
  // so dQ/dtau_j = dQ_j/dtau_j, and the cost is linear in the number of thrusters. The thrust
  // must enter linearly (Q_j = S_j tau_j) for S to mean anything.
  const GiNaC::exset taus(s.tau.begin(), s.tau.end());
  if (f.thrusters.size() != n)
    throw std::logic_error("generalized forces: " + std::to_string(f.thrusters.size()) +
                           " thruster terms for " + std::to_string(n) + " thrusters");
  for (unsigned j = 0; j < n; ++j)
    for (unsigned i = 0; i < 6; ++i) {
      const ex& Q_ij = f.thrusters[j](i, 0);
      eom.S(i, j) = Q_ij.diff(s.tau[j]);
      if (holds_any(eom.S(i, j), taus) || !(Q_ij - eom.S(i, j) * s.tau[j]).expand().is_zero())
        throw std::logic_error("generalized thrust force is not linear in tau (row " +
                               std::to_string(i) + ", thruster " + std::to_string(j) + ")");
    }
  return eom;
}

}  // namespace remora::gen
