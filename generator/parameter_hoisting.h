// Hoisting of what the parameters alone decide: every subexpression of the emitted outputs that
// reads parameters and numbers only (m + m_ax, rho Vol g, 1/(J_zz + J_zz^a), ...) becomes a
// derived value, computed once per parameter set by the generated prepare(params) and read by
// every function as d.cN. Inside a sum or a product, the parameter-only operands are grouped
// first, 2 m x y -> (2 m) x y, so the group is hoisted as one value.
#pragma once

#include <string>
#include <unordered_set>
#include <vector>

#include "expression_graph.h"

namespace remora::gen {

struct DerivedValues {
  /// The parameter-only node of each derived value, in the order c0, c1, ... (first use in the
  /// outputs, children in canonical-key order: as deterministic as the graph).
  std::vector<int> nodes;
  /// The graph's symbol name of derived value k: derived_symbol(k).
  static std::string symbol(std::size_t k);
  /// The field name in DerivedParams: "c" + k.
  static std::string field(std::size_t k);
  /// Whether a symbol name is a derived value's; its index then follows the prefix.
  static bool is_derived(const std::string& symbol_name);
  static std::size_t index_of(const std::string& symbol_name);
};

/// The outputs rewritten with every maximal parameter-only subexpression replaced by a derived
/// value's symbol. `parameters` holds the symbol names that are parameters.
std::vector<int> hoist_parameters(ExpressionGraph& graph, std::vector<int> outputs,
                                  const std::unordered_set<std::string>& parameters,
                                  DerivedValues* derived);

}  // namespace remora::gen
