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

// Per kind (sum or product) and pair of operand keys (the smaller first): the pair's nodes and
// how many sums or products of more than two operands have both.
using PairKey = std::tuple<int /*kind*/, std::uint64_t, std::uint64_t>;
using PairCount = std::map<PairKey, std::pair<std::pair<int, int>, int>>;

PairCount count_pairs(const ExpressionGraph& g, const std::vector<int>& outputs) {
  PairCount count;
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
  return count;
}

// The pair shared by the most sums or products (at least two), the first in key order among
// equals; false when none is shared.
struct SharedPair {
  NodeKind kind;
  int a, b;
};
bool most_shared_pair(const PairCount& count, SharedPair* shared) {
  const std::pair<std::pair<int, int>, int>* best = nullptr;
  NodeKind best_kind = NodeKind::add;
  for (const auto& [key, value] : count)
    if (value.second >= 2 && (best == nullptr || value.second > best->second)) {
      best = &value;
      best_kind = static_cast<NodeKind>(std::get<0>(key));
    }
  if (best == nullptr) return false;
  *shared = {best_kind, best->first.first, best->first.second};
  return true;
}

// The operands of a sum or product of the pair's kind with `pair` in place of a and b, when it
// has both; a repeated operand (a*a*b) keeps its other copies. False when it has not both.
bool with_pair(const SharedPair& p, int pair, std::vector<int>* children) {
  const std::vector<int>& c = *children;
  if (std::find(c.begin(), c.end(), p.a) == c.end() ||
      std::find(c.begin(), c.end(), p.b) == c.end())
    return false;
  std::vector<int> rest;
  for (int x : c)
    if (x != p.a && x != p.b) rest.push_back(x);
  const auto copies = [&c](int x) { return std::count(c.begin(), c.end(), x); };
  for (long k = 1; k < copies(p.a); ++k) rest.push_back(p.a);
  for (long k = 1; k < copies(p.b); ++k) rest.push_back(p.b);
  rest.push_back(pair);
  *children = std::move(rest);
  return true;
}

// The DAG rebuilt with `pair` in place of the pair's operands wherever both occur together.
void replace_pair(ExpressionGraph& g, const SharedPair& p, int pair, std::vector<int>* outputs) {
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
    if (n.kind == p.kind && children.size() >= 3 && with_pair(p, pair, &children)) changed = true;
    const int result = changed ? g.rebuild(n, std::move(children)) : id;
    memo.emplace(id, result);
    return result;
  };
  for (int& o : *outputs) o = rewrite(o);
}

}  // namespace

std::vector<int> extract_common_operands(ExpressionGraph& g, std::vector<int> outputs) {
  for (int round = 0; round < kMaxRounds; ++round) {
    SharedPair p{};
    if (!most_shared_pair(count_pairs(g, outputs), &p)) break;
    const int pair = p.kind == NodeKind::mul ? g.product(1.0, "1", {p.a, p.b}) : g.sum({p.a, p.b});
    replace_pair(g, p, pair, &outputs);
  }
  return outputs;
}

}  // namespace remora::gen
