// The bodies of the emitted functions: every output expression of every function is lowered into
// one expression graph (Horner-factored, factoring.h), what the parameters alone decide is hoisted
// into prepare (parameter_hoisting.h), common operand pairs are extracted over all of them at
// once (common_operands.h) so that an output is the same expression wherever it is emitted, and
// each function gets its own CSE pool of _tmpN temporaries (cse.h) printed as C++ (printer.h).
// A body is data: the (lhs, rhs) pairs of its inputs, temporaries and outputs, which the
// templates lay out (render.h).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "body_frame.h"
#include "function_spec.h"
#include "printer.h"
#include "symbols.h"

namespace remora::gen {

/// A value the body reads from its arguments before it computes: const type name = value;
struct BodyInput {
  std::string type;       // "Scalar", "Params<Scalar>&"
  std::string name;       // "phi", "u_r", "p"
  std::string value;      // "q(3)", "qdot(0) - v_c_w(0)", "prepared.params()"
  bool relative = false;  // a velocity relative to the water (equations.md §3, eq. 28)
};

/// What a body computes of one output: assignments through a local reference to the output
/// pointer's target, or (returned) the single assignment of the local the function returns.
struct OutputBody {
  std::string name;   // the pointer argument, or the returned local ("M", "T")
  std::string local;  // the reference the assignments write through ("M_"); empty when returned
  std::string type;   // the target's type without its Scalar ("Matrix6")
  bool returned = false;
  bool symmetric = false;              // square: the upper triangle assigned, then mirrored
  std::vector<Statement> assignments;  // lhs is an element of local, or the returned local
  std::vector<Statement> mirrored;     // a symmetric output's lower triangle, from the upper
};

/// A function body as data: the templates (templates/model.hpp.mustache) write its statements,
/// guards and comments.
struct FunctionBody {
  std::vector<std::string> unused_arguments;  // cast to void: the body reads nothing of them
  std::vector<BodyInput> inputs;              // in the order the body declares them
  std::vector<Statement> temporaries;         // const Scalar lhs = rhs;
  std::vector<OutputBody> outputs;            // in the order of FunctionSpec::outputs
  long ops_before_cse = 0;
  long ops_after_cse = 0;
};

struct ModelBodies {
  std::vector<FunctionBody> functions;  // in the order of the FunctionSpecs
  FunctionBody prepare;  // prepare(p): the derived values (parameter_hoisting.h), one output d
  std::vector<std::string> derived_expressions;  // C++ text of c0, c1, ... in terms of p
};

/// The body of each function in its form with_euler_trig (function_spec.h: the sines and
/// cosines of the angles read from `trig`), every parameter-only subexpression hoisted into
/// prepare. The outputs may name the intermediates of `bindings` (body_frame.h): each is
/// computed once.
ModelBodies print_function_bodies(const ModelSymbols& symbols,
                                  const std::vector<FunctionSpec>& functions,
                                  const std::vector<Binding>& bindings, bool factor_sums);

}  // namespace remora::gen
