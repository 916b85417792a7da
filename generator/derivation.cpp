#include "derivation.h"

#include "forward_dynamics.h"

namespace remora::gen {

DerivedModel derive_model(const VehicleDescription& vehicle) {
  DerivedModel d;
  d.symbols = make_symbols(vehicle);
  d.kinematics = make_kinematics(d.symbols);
  d.energies = make_energies(d.symbols, d.kinematics);
  d.forces = make_generalized_forces(d.symbols, d.kinematics);
  d.eom = derive_equations_of_motion(d.symbols, d.energies, d.forces);
  check_mass_matrix_factorisation(d.symbols, d.kinematics, d.energies, d.eom);
  d.qddot = structured_forward_dynamics(d.symbols, d.kinematics, d.energies, d.eom);

  // Structural values (`fixed: true` in the vehicle file) are folded into what is emitted, so
  // that a zero removes its terms; every other value stays a runtime parameter.
  GiNaC::exmap fixed;
  for (std::size_t i = 0; i < d.symbols.table.size(); ++i) {
    const Parameter& p = d.symbols.table[i];
    if (!p.fixed) continue;
    fixed[d.symbols.params[i]] = p.value == 0.0 ? GiNaC::ex(0) : GiNaC::ex(GiNaC::numeric(p.value));
  }
  if (!fixed.empty()) {
    const auto fold = [&fixed](GiNaC::matrix& m) {
      m = GiNaC::ex_to<GiNaC::matrix>(m.subs(fixed));
    };
    fold(d.eom.M);
    fold(d.eom.H);
    fold(d.eom.S);
    fold(d.qddot);
    d.energies.T = d.energies.T.subs(fixed);
    d.energies.V = d.energies.V.subs(fixed);
  }
  return d;
}

}  // namespace remora::gen
