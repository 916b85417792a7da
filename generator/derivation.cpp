#include "derivation.h"

#include <cmath>

#include "forward_dynamics.h"

namespace remora::gen {

namespace {

// The exact rational equal to a finite double: its 53-bit significand times a power of two. A
// fixed value of 2.5 or 0.1 is folded as the very double the file gives (2.5 = 5/2; 0.1 =
// 3602879701896397/2^55), so that the code emitted from it, and the proof, stay exact.
GiNaC::ex exact_rational(double value) {
  if (value == 0.0) return 0;
  int exponent = 0;
  const double fraction = std::frexp(value, &exponent);  // value = fraction * 2^exponent
  const auto significand = static_cast<long long>(std::ldexp(fraction, 53));  // exact
  return GiNaC::numeric(significand) * GiNaC::pow(GiNaC::numeric(2), exponent - 53);
}

// Lagrange's outputs as derived: tau_gen = M qddot + H.
EmittedOutputs expanded_outputs(const DerivedModel& d) {
  EmittedOutputs out{{}, d.eom.M, d.eom.H, d.eom.S, d.qddot, GiNaC::matrix(6, 1)};
  for (unsigned i = 0; i < 6; ++i) {
    GiNaC::ex e = d.eom.H(i, 0);
    for (unsigned j = 0; j < 6; ++j) e += d.eom.M(i, j) * d.symbols.qddot[j];
    out.tau_gen(i, 0) = e;
  }
  return out;
}

}  // namespace

DerivedModel derive_model(const VehicleDescription& vehicle, const DerivationOptions& options) {
  DerivedModel d;
  d.symbols = make_symbols(vehicle);
  d.kinematics = make_kinematics(d.symbols);
  d.energies = make_energies(d.symbols, d.kinematics);
  d.forces = make_generalized_forces(d.symbols, d.kinematics);
  d.eom = derive_equations_of_motion(d.symbols, d.energies, d.forces);
  check_mass_matrix_factorisation(d.symbols, d.kinematics, d.energies, d.eom);
  d.qddot = structured_forward_dynamics(d.symbols, d.kinematics, d.energies, d.eom);

  d.form = options.form;
  d.emitted = expanded_outputs(d);
  if (options.form == EmittedForm::factored) {
    const EmittedOutputs expanded = d.emitted;
    d.emitted =
        body_frame_form(d.symbols, d.kinematics, d.energies, d.forces, d.eom, options.perturbation);
    d.proof = prove_against_lagrange(d.symbols, d.eom, d.emitted, options.proof_points);
    // Where the proof fails, the output falls back to Lagrange's expanded expressions.
    const std::pair<const char*, GiNaC::matrix EmittedOutputs::*> outputs[] = {
        {"M", &EmittedOutputs::M},
        {"H", &EmittedOutputs::H},
        {"S", &EmittedOutputs::S},
        {"qddot", &EmittedOutputs::qddot},
        {"tau_gen", &EmittedOutputs::tau_gen}};
    for (const auto& [name, member] : outputs) {
      const OutputProof& p = d.proof.of(name);
      if (p.equal) continue;
      d.emitted.*member = expanded.*member;
      d.notes.push_back(std::string("the body-frame form of ") + name + " is not Lagrange's (" +
                        p.mismatch + "): " + name + " is emitted in the expanded form");
    }
  }

  // Structural values (`fixed: true` in the vehicle file) are folded into what is emitted, so
  // that a zero removes its terms; every other value stays a runtime parameter.
  GiNaC::exmap fixed;
  for (std::size_t i = 0; i < d.symbols.table.size(); ++i) {
    const Parameter& p = d.symbols.table[i];
    if (!p.fixed) continue;
    fixed[d.symbols.params[i]] = exact_rational(p.value);
  }
  if (!fixed.empty()) {
    const auto fold = [&fixed](GiNaC::matrix& m) {
      m = GiNaC::ex_to<GiNaC::matrix>(m.subs(fixed));
    };
    for (Binding& b : d.emitted.bindings) b.value = b.value.subs(fixed);
    fold(d.emitted.M);
    fold(d.emitted.H);
    fold(d.emitted.S);
    fold(d.emitted.qddot);
    fold(d.emitted.tau_gen);
    d.energies.T = d.energies.T.subs(fixed);
    d.energies.V = d.energies.V.subs(fixed);
  }
  return d;
}

}  // namespace remora::gen
