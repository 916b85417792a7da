// C++ text of an expression graph under a CSE plan (docs/model.md, "The generator"): literals as
// Scalar(...) at full precision, integer powers as products, x^(1/2) as std::sqrt, every math
// call std::-qualified, sums with negative terms printed as subtractions, negative powers as
// divisions. Also counts the operations of what it prints.
#pragma once

#include <functional>
#include <set>
#include <string>
#include <vector>

#include "cse.h"
#include "expression_graph.h"

namespace remora::gen {

struct Assignment {
  std::string target;  // C++ lvalue, e.g. "M(0, 1)"
  int node;            // what is printed (factored)
  int raw_node;        // the expression as derived, for the op count before CSE
};

/// One printed assignment, lhs = rhs: the templates write the declaration, the "=" and the ";".
struct Statement {
  std::string lhs;  // "_tmp0", "M_(0, 1)"
  std::string rhs;  // "std::sin(phi)", "_tmp3 * p.m"
};

struct PrintedBlock {
  std::vector<Statement> temporaries;  // {"_tmp0", "std::sin(phi)"}, in the order they are defined
  std::vector<Statement> assignments;  // {target, expression}, one per output entry
  long ops_before_cse = 0;  // operations of the outputs as trees, every shared subtree recounted
  long ops_after_cse = 0;   // operations actually printed
  std::set<std::string> used_symbols;
};

/// Maps a symbol's name to the C++ text that reads it (e.g. "p_m" -> "p.m").
using SymbolText = std::function<std::string(const std::string& symbol_name)>;

/// The C++ text of a function of one symbol, f(symbol), when the caller has it already (e.g.
/// "sin", "phi" -> "trig.sin_phi"); "" to print the call ("std::sin(phi)").
using FunctionText =
    std::function<std::string(const std::string& function, const std::string& symbol_name)>;

/// `function_text` (optional) names the function values the code receives instead of computing
/// them; each still counts as one operation (it is computed once, by the caller).
PrintedBlock print_block(const ExpressionGraph& graph, const CsePlan& plan,
                         const std::vector<Assignment>& outputs, const SymbolText& symbol_text,
                         const FunctionText& function_text = {});

/// A double as a C++ literal that round-trips: "Scalar(0.123...)".
std::string scalar_literal(double v);

}  // namespace remora::gen
