#include "common_operands.h"

#include <algorithm>
#include <functional>
#include <map>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

namespace remora::gen {

namespace {

constexpr int kMaxRounds = 500;

// A sum or product of more operands than this is not searched for pairs: its pairs grow with
// the square of its size (a 1000-thruster S tau has sums of 1000 terms, half a million pairs per
// round, each round), while the built-in vehicles' largest have 8 (micro_auv) and 10
// (bluerov2_heavy) operands and lose nothing.
constexpr std::size_t kMaxPairedOperands = 64;

std::vector<int> reachable(const ExpressionGraph& g, const std::vector<int>& outputs) {
  std::vector<int> order, stack(outputs.begin(), outputs.end());
  std::unordered_set<int> seen;
  while (!stack.empty()) {
    const int id = stack.back();
    stack.pop_back();
    if (!seen.insert(id).second) continue;
    order.push_back(id);
    for (int c : g.node(id).children) stack.push_back(c);
  }
  return order;
}

bool is_pairable(const ExpressionGraph& g, int id) {
  const Node& n = g.node(id);
  return n.kind == NodeKind::add || n.kind == NodeKind::mul;
}

// Operands that may form a pair: every child but a numeric coefficient of a product.
std::vector<int> operands(const ExpressionGraph& g, const Node& n) {
  std::vector<int> out;
  for (int c : n.children)
    if (!(n.kind == NodeKind::mul && g.node(c).kind == NodeKind::number)) out.push_back(c);
  return out;
}

}  // namespace

std::vector<int> extract_common_operands(ExpressionGraph& g, std::vector<int> outputs) {
  for (int round = 0; round < kMaxRounds; ++round) {
    // Count every operand pair of every product and sum with more than two operands.
    using PairKey = std::tuple<int /*kind*/, std::uint64_t, std::uint64_t>;
    std::map<PairKey, std::pair<std::pair<int, int>, int>> count;
    for (int id : reachable(g, outputs)) {
      if (!is_pairable(g, id)) continue;
      const Node& n = g.node(id);
      const std::vector<int> ops = operands(g, n);
      if (ops.size() < 3 || ops.size() > kMaxPairedOperands) continue;
      for (std::size_t i = 0; i < ops.size(); ++i)
        for (std::size_t j = i + 1; j < ops.size(); ++j) {
          std::uint64_t ka = g.node(ops[i]).key, kb = g.node(ops[j]).key;
          int a = ops[i], b = ops[j];
          if (ka > kb) {
            std::swap(ka, kb);
            std::swap(a, b);
          }
          auto& slot = count[{static_cast<int>(n.kind), ka, kb}];
          slot = {{a, b}, slot.second + 1};
        }
    }
    const std::pair<std::pair<int, int>, int>* best = nullptr;
    NodeKind best_kind = NodeKind::add;
    for (const auto& [key, value] : count)
      if (value.second >= 2 && (best == nullptr || value.second > best->second)) {
        best = &value;
        best_kind = static_cast<NodeKind>(std::get<0>(key));
      }
    if (best == nullptr) break;
    const int a = best->first.first, b = best->first.second;
    const int pair = best_kind == NodeKind::mul ? g.product(1.0, "1", {a, b}) : g.sum({a, b});

    // Rebuild the DAG with the pair in place of a and b wherever both occur together.
    std::unordered_map<int, int> memo;
    std::function<int(int)> rewrite = [&](int id) -> int {
      const auto hit = memo.find(id);
      if (hit != memo.end()) return hit->second;
      const Node n = g.node(id);
      std::vector<int> children;
      bool changed = false;
      for (int c : n.children) {
        const int r = rewrite(c);
        changed = changed || r != c;
        children.push_back(r);
      }
      if (n.kind == best_kind && children.size() >= 3) {
        auto ia = std::find(children.begin(), children.end(), a);
        auto ib = std::find(children.begin(), children.end(), b);
        if (ia != children.end() && ib != children.end()) {
          std::vector<int> rest;
          for (int c : children)
            if (c != a && c != b) rest.push_back(c);
          // A repeated operand (a*a*b) keeps its other copies.
          const auto copies = [&](int x) {
            return std::count(children.begin(), children.end(), x);
          };
          for (long k = 1; k < copies(a); ++k) rest.push_back(a);
          for (long k = 1; k < copies(b); ++k) rest.push_back(b);
          rest.push_back(pair);
          children = std::move(rest);
          changed = true;
        }
      }
      const int result = changed ? g.rebuild(n, std::move(children)) : id;
      memo.emplace(id, result);
      return result;
    };
    for (int& o : outputs) o = rewrite(o);
  }
  return outputs;
}

}  // namespace remora::gen
