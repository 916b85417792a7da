#include "parameter_hoisting.h"

#include <functional>
#include <unordered_map>

namespace remora::gen {

namespace {
constexpr const char* kPrefix = "derived_c";
}

std::string DerivedValues::symbol(std::size_t k) { return kPrefix + std::to_string(k); }
std::string DerivedValues::field(std::size_t k) { return "c" + std::to_string(k); }
bool DerivedValues::is_derived(const std::string& name) { return name.rfind(kPrefix, 0) == 0; }
std::size_t DerivedValues::index_of(const std::string& name) {
  return static_cast<std::size_t>(std::stoul(name.substr(std::string(kPrefix).size())));
}

std::vector<int> hoist_parameters(ExpressionGraph& g, std::vector<int> outputs,
                                  const std::unordered_set<std::string>& parameters,
                                  DerivedValues* derived) {
  std::unordered_map<int, bool> only_memo;
  std::function<bool(int)> parameter_only = [&](int id) -> bool {
    const auto hit = only_memo.find(id);
    if (hit != only_memo.end()) return hit->second;
    const Node& n = g.node(id);
    bool only = true;
    if (n.kind == NodeKind::symbol) {
      only = parameters.count(n.name) != 0;
    } else if (n.kind != NodeKind::number) {
      for (int c : n.children) only = only && parameter_only(c);
    }
    only_memo.emplace(id, only);
    return only;
  };
  const auto is_atomic = [&](int id) {
    const NodeKind k = g.node(id).kind;
    return k == NodeKind::symbol || k == NodeKind::number;
  };

  std::unordered_map<int, int> symbol_of;  // parameter-only node -> its derived symbol
  const auto hoist = [&](int id) -> int {
    const auto hit = symbol_of.find(id);
    if (hit != symbol_of.end()) return hit->second;
    const int s = g.symbol(DerivedValues::symbol(derived->nodes.size()));
    derived->nodes.push_back(id);
    symbol_of.emplace(id, s);
    return s;
  };

  std::unordered_map<int, int> memo;
  std::function<int(int)> rewrite = [&](int id) -> int {
    const auto hit = memo.find(id);
    if (hit != memo.end()) return hit->second;
    int result = id;
    if (parameter_only(id)) {
      // A bare -p.x stays inline: the printer writes it as a subtraction, at no cost.
      const Node& n = g.node(id);
      const bool negated_atom =
          n.kind == NodeKind::mul && n.children.size() == 2 && is_atomic(n.children[0]) &&
          is_atomic(n.children[1]) &&
          (g.node(n.children[0]).value == -1.0 || g.node(n.children[1]).value == -1.0);
      result = is_atomic(id) || negated_atom ? id : hoist(id);
    } else {
      const Node n = g.node(id);
      std::vector<int> grouped, rest;
      bool unit_coefficient = true;  // a product's ±1 costs nothing (printed as a sign)
      for (int c : n.children) {
        if ((n.kind == NodeKind::add || n.kind == NodeKind::mul) && parameter_only(c)) {
          grouped.push_back(c);
          const Node& cn = g.node(c);
          if (cn.kind == NodeKind::number && cn.value != 1.0 && cn.value != -1.0)
            unit_coefficient = false;
        } else {
          rest.push_back(c);
        }
      }
      std::size_t non_numbers = 0;
      for (int c : grouped) non_numbers += g.node(c).kind == NodeKind::number ? 0 : 1;
      const bool group = non_numbers >= 2 || (non_numbers == 1 && !unit_coefficient) ||
                         (n.kind == NodeKind::add && grouped.size() >= 2);
      std::vector<int> children;
      if (group) {
        for (int c : rest) children.push_back(rewrite(c));
        children.push_back(hoist(g.rebuild(n, grouped)));
      } else {
        for (int c : n.children) children.push_back(rewrite(c));
      }
      result = children == n.children ? id : g.rebuild(n, std::move(children));
    }
    memo.emplace(id, result);
    return result;
  };
  for (int& o : outputs) o = rewrite(o);
  return outputs;
}

}  // namespace remora::gen
