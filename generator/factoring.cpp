#include "factoring.h"

#include <map>

namespace remora::gen {

namespace {

// A term of a sum: coefficient times a product of factors (base key -> base id, multiplicity).
struct Monomial {
  double coefficient = 1.0;
  std::string coefficient_exact = "1";
  std::map<std::uint64_t, std::pair<int, long>> factors;  // keyed by canonical key: ordered
};

Monomial monomial_of(const ExpressionGraph& g, int id) {
  Monomial m;
  auto add_factor = [&](int f) {
    const Node& n = g.node(f);
    if (n.kind == NodeKind::power && n.exp_den == 1 && n.exp_num > 1) {
      const int base = n.children[0];
      auto& slot = m.factors[g.node(base).key];
      slot = {base, slot.second + n.exp_num};
    } else {
      auto& slot = m.factors[n.key];
      slot = {f, slot.second + 1};
    }
  };
  const Node& n = g.node(id);
  if (n.kind == NodeKind::number) {
    m.coefficient = n.value;
    m.coefficient_exact = n.name;
  } else if (n.kind == NodeKind::mul) {
    for (int c : n.children) {
      const Node& cn = g.node(c);
      if (cn.kind == NodeKind::number) {
        m.coefficient = cn.value;
        m.coefficient_exact = cn.name;
      } else {
        add_factor(c);
      }
    }
  } else {
    add_factor(id);
  }
  return m;
}

int node_of(ExpressionGraph& g, const Monomial& m) {
  std::vector<int> factors;
  factors.reserve(m.factors.size());
  for (const auto& [key, f] : m.factors) factors.push_back(g.power(f.first, f.second));
  return g.product(m.coefficient, m.coefficient_exact, std::move(factors));
}

// f * node, merged into node's product when node is one.
int multiply(ExpressionGraph& g, int f, int node) {
  Monomial m = monomial_of(g, node);
  const Node& n = g.node(node);
  if (n.kind == NodeKind::add) {
    m = Monomial{};
    m.factors[n.key] = {node, 1};
  }
  auto& slot = m.factors[g.node(f).key];
  slot = {f, slot.second + 1};
  return node_of(g, m);
}

int horner(ExpressionGraph& g, std::vector<Monomial> terms) {
  if (terms.size() == 1) return node_of(g, terms[0]);
  std::map<std::uint64_t, std::pair<int, int>> count;  // key -> (base id, number of terms)
  for (const Monomial& t : terms)
    for (const auto& [key, f] : t.factors) {
      auto& c = count[key];
      c = {f.first, c.second + 1};
    }
  std::uint64_t best = 0;
  int best_id = -1, best_count = 1;
  for (const auto& [key, c] : count)
    if (c.second > best_count) {  // strictly more: ties keep the smaller key
      best = key;
      best_id = c.first;
      best_count = c.second;
    }
  if (best_id < 0) {
    std::vector<int> nodes;
    nodes.reserve(terms.size());
    for (const Monomial& t : terms) nodes.push_back(node_of(g, t));
    return g.sum(std::move(nodes));
  }
  std::vector<Monomial> with, rest;
  for (Monomial& t : terms) {
    auto it = t.factors.find(best);
    if (it == t.factors.end()) {
      rest.push_back(std::move(t));
      continue;
    }
    if (--it->second.second == 0) t.factors.erase(it);
    with.push_back(std::move(t));
  }
  const int factored = multiply(g, best_id, horner(g, std::move(with)));
  if (rest.empty()) return factored;
  const int remainder = horner(g, std::move(rest));
  std::vector<int> nodes{factored};
  const Node& r = g.node(remainder);
  if (r.kind == NodeKind::add)
    nodes.insert(nodes.end(), r.children.begin(), r.children.end());
  else
    nodes.push_back(remainder);
  return g.sum(std::move(nodes));
}

}  // namespace

int Factoring::factor(int id) {
  const auto cached = memo_.find(id);
  if (cached != memo_.end()) return cached->second;
  const Node n = g_.node(id);  // copy: the graph grows below
  int result = id;
  switch (n.kind) {
    case NodeKind::symbol:
    case NodeKind::number: break;
    case NodeKind::add: {
      std::vector<Monomial> terms;
      terms.reserve(n.children.size());
      for (int c : n.children) terms.push_back(monomial_of(g_, factor(c)));
      result = horner(g_, std::move(terms));
      break;
    }
    case NodeKind::mul: {
      double coefficient = 1.0;
      std::string exact = "1";
      std::vector<int> factors;
      for (int c : n.children) {
        const Node& cn = g_.node(c);
        if (cn.kind == NodeKind::number) {
          coefficient = cn.value;
          exact = cn.name;
        } else {
          factors.push_back(factor(c));
        }
      }
      result = g_.product(coefficient, exact, std::move(factors));
      break;
    }
    case NodeKind::power:
      // Integer powers get their base factored; half-integer ones are left as they are.
      if (n.exp_den == 1) result = g_.power(factor(n.children[0]), n.exp_num);
      break;
    case NodeKind::function: {
      // Factored arguments: |a x + a y| and the a (x + y) elsewhere become one node.
      std::vector<int> args;
      args.reserve(n.children.size());
      for (int c : n.children) args.push_back(factor(c));
      result = g_.function(n.name, std::move(args));
      break;
    }
  }
  memo_.emplace(id, result);
  return result;
}

}  // namespace remora::gen
