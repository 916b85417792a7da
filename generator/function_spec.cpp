#include "function_spec.h"

#include <algorithm>
#include <stdexcept>

namespace remora::gen {

std::string type_name(ValueType type) {
  switch (type) {
    case ValueType::scalar: return "Scalar";
    case ValueType::params: return "PreparedParams";
    case ValueType::vector3: return "Vector3";
    case ValueType::vector6: return "Vector6";
    case ValueType::matrix6: return "Matrix6";
    case ValueType::thrust_vector: return "ThrustVector";
    case ValueType::input_matrix: return "InputMatrix";
    case ValueType::euler_trig: return "EulerTrig";
  }
  throw std::logic_error("unknown value type");
}

bool is_vehicle_type(ValueType type) {
  return type == ValueType::params || type == ValueType::thrust_vector ||
         type == ValueType::input_matrix || type == ValueType::euler_trig;
}

const OutputShape* FunctionSpec::returned_output() const {
  for (const OutputShape& o : outputs)
    if (o.returned) return &o;
  return nullptr;
}

const Argument* FunctionSpec::argument(ArgumentRole role) const {
  for (const Argument& a : arguments)
    if (a.role == role) return &a;
  return nullptr;
}

namespace {

const Argument kParams{ValueType::params, "prepared", ArgumentRole::parameters};
const Argument kQ{ValueType::vector6, "q", ArgumentRole::coordinates};
const Argument kQdot{ValueType::vector6, "qdot", ArgumentRole::velocities};
const Argument kCurrent{ValueType::vector3, "v_c_w", ArgumentRole::current};
const Argument kTau{ValueType::thrust_vector, "tau", ArgumentRole::thrusts};
const Argument kQddot{ValueType::vector6, "qddot", ArgumentRole::accelerations};
const Argument kTrig{ValueType::euler_trig, "trig", ArgumentRole::trig};

OutputShape mass_matrix_output(const GiNaC::matrix& M) {
  return {"M", ValueType::matrix6, 6, 6, /*symmetric=*/true, /*returned=*/false, M};
}
OutputShape bias_output(const GiNaC::matrix& H) {
  return {"H", ValueType::vector6, 6, 1, false, false, H};
}
OutputShape input_matrix_output(const GiNaC::matrix& S) {
  return {"S", ValueType::input_matrix, S.rows(), S.cols(), false, false, S};
}
OutputShape returned_scalar(const std::string& name, const GiNaC::ex& e) {
  return {name, ValueType::scalar, 1, 1, false, /*returned=*/true, GiNaC::matrix{{e}}};
}

// A function of the given inputs and outputs: each pointer output also becomes the argument of
// its name, after the inputs.
FunctionSpec function(std::string name, std::string doc, std::vector<Argument> inputs,
                      std::vector<OutputShape> outputs) {
  FunctionSpec f{std::move(name), std::move(doc), std::move(inputs), std::move(outputs)};
  for (const OutputShape& o : f.outputs) {
    if (o.values.rows() != o.rows || o.values.cols() != o.cols)
      throw std::logic_error(f.name + ": output " + o.name + " is not " + std::to_string(o.rows) +
                             "x" + std::to_string(o.cols));
    if (!o.returned) f.arguments.push_back({o.type, o.name, ArgumentRole::output});
  }
  return f;
}

}  // namespace

std::vector<FunctionSpec> model_functions(const DerivedModel& d) {
  const GiNaC::matrix& M = d.emitted.M;
  const GiNaC::matrix& H = d.emitted.H;
  const GiNaC::matrix& S = d.emitted.S;
  std::vector<FunctionSpec> f;
  f.push_back(
      function("mass_matrix",
               "M(q) = d2T/dqdot2 [kg, kg m, kg m^2] (equations.md §2; full, not diagonal — "
               "erratum).",
               {kParams, kQ}, {mass_matrix_output(M)}));
  f.push_back(function("bias_vector",
                       "H(q, qdot_r): Coriolis/centripetal, damping at relative velocity, gravity "
                       "and buoyancy [N, N m] (equations.md §2–3).",
                       {kParams, kQ, kQdot, kCurrent}, {bias_output(H)}));
  f.push_back(function("input_matrix",
                       "S(q) = J(q)^T B: generalized force per newton of thrust (equations.md §2).",
                       {kParams, kQ}, {input_matrix_output(S)}));
  f.push_back(function("dynamics", "M, H and S together, sharing their temporaries.",
                       {kParams, kQ, kQdot, kCurrent},
                       {mass_matrix_output(M), bias_output(H), input_matrix_output(S)}));
  f.push_back(function("inverse_dynamics",
                       "tau_gen = M(q) qddot + H(q, qdot_r) [N, N m]: the generalized force that "
                       "gives the accelerations qddot (no S; what eq. (43) needs).",
                       {kParams, kQ, kQdot, kCurrent, kQddot},
                       {{"tau_gen", ValueType::vector6, 6, 1, false, false, d.emitted.tau_gen}}));
  f.push_back(function("forward_dynamics",
                       "qddot = M^{-1} (S tau - H) [m/s^2, rad/s^2], through M^{-1} = J^{-1} "
                       "M_b^{-1} J^{-T} (checked by the generator; singular at theta = ±pi/2).",
                       {kParams, kQ, kQdot, kCurrent, kTau},
                       {{"qddot", ValueType::vector6, 6, 1, false, false, d.emitted.qddot}}));
  f.push_back(function("kinetic_energy", "T(q, qdot_r) [J], paper eq. (11), at relative velocity.",
                       {kParams, kQ, kQdot, kCurrent}, {returned_scalar("T", d.energies.T)}));
  f.push_back(function("potential_energy", "V(q) = V_g + V_b [J], paper eqs. (12)–(14).",
                       {kParams, kQ}, {returned_scalar("V", d.energies.V)}));
  return f;
}

FunctionSpec with_euler_trig(FunctionSpec f) {
  const auto q = std::find_if(f.arguments.begin(), f.arguments.end(), [](const Argument& a) {
    return a.role == ArgumentRole::coordinates;
  });
  if (q != f.arguments.end()) f.arguments.insert(q + 1, kTrig);
  return f;
}

}  // namespace remora::gen
