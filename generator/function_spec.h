// The emitted functions as data: per function its name, its doc comment, its arguments (type,
// name, role) and the shapes of its outputs with their GiNaC expressions. Nothing here is C++
// text: the renderer (render.h) builds every signature from these fields and the body printer
// (function_body.h) reads the inputs and writes the outputs from them.
#pragma once

#include <ginac/ginac.h>

#include <string>
#include <vector>

#include "derivation.h"

namespace remora::gen {

/// The value types of the generated interface, each templated on Scalar; the vehicle types are
/// declared per vehicle (Params in params.hpp, ThrustVector and InputMatrix in model.hpp).
enum class ValueType {
  scalar,
  params,
  vector3,
  vector6,
  matrix6,
  thrust_vector,
  input_matrix,
  euler_trig,  // sin and cos of q's Euler angles (EulerTrig in model.hpp)
};

/// "Params", "Vector6", ...; "Scalar" for ValueType::scalar.
std::string type_name(ValueType type);
/// Whether the type is one of the vehicle's own (its name needs the vehicle's namespace where
/// Model's member aliases of the same name would hide it).
bool is_vehicle_type(ValueType type);

/// What an argument carries, hence how the body reads it (equations.md §1–§3).
enum class ArgumentRole {
  parameters,     // the prepared parameters: p.<name> and the derived d.cN
  coordinates,    // q = [x y z phi theta psi]
  velocities,     // qdot; the body works at the relative velocity qdot_r (equations.md §3, eq. 28)
  current,        // v_c_w, the world-frame water current
  accelerations,  // qddot, the generalized accelerations (inverse dynamics' input)
  thrusts,        // tau, in kThrusterNames order
  trig,           // sin and cos of phi, theta, psi, given by the caller (euler_trig(q))
  output,         // an output written through a pointer that may be null
};

struct Argument {
  ValueType type;
  std::string name;
  ArgumentRole role;
};

/// One output of a function: a matrix of expressions written through the pointer argument of the
/// same name, or (returned) a single value the function returns.
struct OutputShape {
  std::string name;  // "M"; for a returned value the name of the local that holds it ("T")
  ValueType type;
  unsigned rows;
  unsigned cols;
  bool symmetric = false;  // square: only the upper triangle is computed, then mirrored
  bool returned = false;   // the function's return value (1x1)
  GiNaC::matrix values;    // rows x cols
};

struct FunctionSpec {
  std::string name;
  std::string doc;                   // one paragraph, without comment markers
  std::vector<Argument> arguments;   // in signature order, the output pointers last
  std::vector<OutputShape> outputs;  // in the order the body computes them

  /// The output the function returns; nullptr when it returns void.
  const OutputShape* returned_output() const;
  /// The argument of a role; nullptr when the function has none.
  const Argument* argument(ArgumentRole role) const;
};

/// The functions of a vehicle's model, in emission order: mass_matrix, bias_vector,
/// input_matrix, dynamics, forward_dynamics, kinetic_energy, potential_energy.
std::vector<FunctionSpec> model_functions(const DerivedModel& model);

/// The function with the sines and cosines of q's Euler angles as an argument (`trig`, right
/// after q), which its body reads instead of computing them; unchanged when it takes no q.
FunctionSpec with_euler_trig(FunctionSpec f);

}  // namespace remora::gen
