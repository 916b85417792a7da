// The bodies of the emitted functions: every output expression of every function is lowered into
// one expression graph (Horner-factored, factoring.h), what the parameters alone decide is hoisted
// into prepare (parameter_hoisting.h), common operand pairs are extracted over all of them at
// once (common_operands.h) so that an output is the same expression wherever it is emitted, and
// each function gets its own CSE pool of _tmpN temporaries (cse.h) printed as C++
// (printer.h), statements broken to at most kMaxColumns (line_breaking.h).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "body_frame.h"
#include "function_spec.h"
#include "symbols.h"

namespace remora::gen {

struct FunctionBody {
  std::string text;  // the statements between the braces, indented, without a final newline
  long ops_before_cse = 0;
  long ops_after_cse = 0;
  std::size_t temporaries = 0;
};

struct ModelBodies {
  std::vector<FunctionBody> functions;  // in the order of the FunctionSpecs
  FunctionBody prepare;                 // prepare(p): the derived values (parameter_hoisting.h)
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
