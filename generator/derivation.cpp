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
  return d;
}

}  // namespace remora::gen
