#include "cse.h"

#include <unordered_set>

namespace remora::gen {

namespace {

bool is_atomic(const Node& n) { return n.kind == NodeKind::symbol || n.kind == NodeKind::number; }

bool is_hoisted_function(const Node& n) {
  return n.kind == NodeKind::function && (n.name == "sin" || n.name == "cos");
}

// How many times the printer writes the base of a power (printer.h): |n| times for x^n, and
// (|n| - 1)/2 times plus once in std::sqrt for x^(n/2).
long base_copies(const Node& n) {
  const long k = n.exp_num < 0 ? -n.exp_num : n.exp_num;
  return n.exp_den == 1 ? k : (k - 1) / 2 + 1;
}

}  // namespace

CsePlan eliminate_common_subexpressions(const ExpressionGraph& graph,
                                        const std::vector<int>& outputs) {
  // Pass 1: parent counts over the DAG (each distinct parent counts once per occurrence), and the
  // non-atomic bases that a power would print more than once, (a + b)*(a + b): those become
  // temporaries too, so that the base is printed and computed once.
  std::unordered_map<int, int> uses;
  std::unordered_set<int> repeated_bases;
  std::unordered_set<int> seen;
  std::vector<int> stack;
  for (int root : outputs) {
    ++uses[root];
    stack.push_back(root);
  }
  while (!stack.empty()) {
    const int id = stack.back();
    stack.pop_back();
    if (!seen.insert(id).second) continue;
    const Node& n = graph.node(id);
    if (n.kind == NodeKind::power && base_copies(n) >= 2 &&
        !is_atomic(graph.node(n.children.at(0))))
      repeated_bases.insert(n.children[0]);
    for (int c : n.children) {
      ++uses[c];
      stack.push_back(c);
    }
  }

  // Pass 2: number temporaries in a fixed post-order (outputs in order, children in key order).
  CsePlan plan;
  std::unordered_set<int> done;
  struct Frame {
    int id;
    std::size_t next_child;
  };
  std::vector<Frame> frames;
  for (int root : outputs) {
    frames.push_back({root, 0});
    while (!frames.empty()) {
      Frame& f = frames.back();
      const Node& n = graph.node(f.id);
      if (done.count(f.id) != 0) {
        frames.pop_back();
        continue;
      }
      if (f.next_child < n.children.size()) {
        const int c = n.children[f.next_child++];
        if (done.count(c) == 0) frames.push_back({c, 0});
        continue;
      }
      done.insert(f.id);
      if (!is_atomic(n) &&
          (uses[f.id] >= 2 || is_hoisted_function(n) || repeated_bases.count(f.id) != 0)) {
        plan.temporary_of.emplace(f.id, static_cast<int>(plan.temporaries.size()));
        plan.temporaries.push_back(f.id);
      }
      frames.pop_back();
    }
  }
  return plan;
}

}  // namespace remora::gen
