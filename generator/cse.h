// Common-subexpression elimination over a set of outputs (after sympy's tree_cse):
// pass 1 counts, over the whole DAG reachable from all outputs at once, how many parents use each
// node; pass 2 walks the outputs in order, children in canonical-key order, and numbers every
// non-atomic node used twice (and every sin/cos, so that each angle's sin and cos are hoisted, and
// every non-atomic base of a power that the printer would write more than once) as the next
// temporary when its subtree is complete, so temporaries come out in dependency order.
#pragma once

#include <unordered_map>
#include <vector>

#include "expression_graph.h"

namespace remora::gen {

struct CsePlan {
  std::vector<int> temporaries;               // node ids, in definition order (_tmp0, _tmp1, ...)
  std::unordered_map<int, int> temporary_of;  // node id -> temporary number
  bool is_temporary(int id) const { return temporary_of.count(id) != 0; }
};

CsePlan eliminate_common_subexpressions(const ExpressionGraph& graph,
                                        const std::vector<int>& outputs);

}  // namespace remora::gen
