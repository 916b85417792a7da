#include "expression_graph.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace remora::gen {

namespace {

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  // splitmix64 finaliser over the running hash: fixed, platform-independent.
  std::uint64_t z = h ^ (v + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2));
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t hash_string(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  return h;
}

std::string to_text(const GiNaC::ex& e) {
  std::ostringstream os;
  os << e;
  return os.str();
}

}  // namespace

int ExpressionGraph::intern(Node n) {
  std::uint64_t h = mix(0x52454d4f5241ULL, static_cast<std::uint64_t>(n.kind));
  h = mix(h, hash_string(n.name));
  h = mix(h, static_cast<std::uint64_t>(n.exp_num));
  h = mix(h, static_cast<std::uint64_t>(n.exp_den));
  if (n.kind == NodeKind::add || n.kind == NodeKind::mul) {
    std::sort(n.children.begin(), n.children.end(), [this](int a, int b) {
      return nodes_[static_cast<std::size_t>(a)].key < nodes_[static_cast<std::size_t>(b)].key;
    });
  }
  for (int c : n.children) h = mix(h, nodes_[static_cast<std::size_t>(c)].key);
  n.key = h;
  const auto it = by_key_.find(h);
  if (it != by_key_.end()) {
    const Node& old = nodes_[static_cast<std::size_t>(it->second)];
    if (old.kind != n.kind || old.name != n.name || old.exp_num != n.exp_num ||
        old.exp_den != n.exp_den || old.children != n.children)
      throw std::logic_error("expression graph: canonical key collision");
    return it->second;
  }
  nodes_.push_back(std::move(n));
  const int id = static_cast<int>(nodes_.size() - 1);
  by_key_.emplace(h, id);
  return id;
}

int ExpressionGraph::number(double value, const std::string& exact) {
  Node n;
  n.kind = NodeKind::number;
  n.name = exact;
  n.value = value;
  return intern(std::move(n));
}

int ExpressionGraph::symbol(const std::string& name) {
  Node n;
  n.kind = NodeKind::symbol;
  n.name = name;
  return intern(std::move(n));
}

namespace {
// The exact text of -x for a GiNaC-printed rational x.
std::string negated_text(const std::string& exact) {
  if (exact == "0") return exact;
  return exact[0] == '-' ? exact.substr(1) : "-" + exact;
}
}  // namespace

int ExpressionGraph::product(double coefficient, const std::string& coefficient_exact,
                             std::vector<int> factors) {
  if (factors.empty()) return number(coefficient, coefficient_exact);
  if (coefficient == 1.0 && factors.size() == 1) return factors[0];
  Node n;
  n.kind = NodeKind::mul;
  if (coefficient != 1.0) factors.push_back(number(coefficient, coefficient_exact));
  n.children = std::move(factors);
  return intern(std::move(n));
}

int ExpressionGraph::sum(std::vector<int> terms) {
  if (terms.size() == 1) return terms[0];
  Node n;
  n.kind = NodeKind::add;
  n.children = std::move(terms);
  return intern(std::move(n));
}

int ExpressionGraph::power(int base, long exponent) {
  if (exponent == 1) return base;
  Node n;
  n.kind = NodeKind::power;
  n.exp_num = exponent;
  n.children.push_back(base);
  return intern(std::move(n));
}

int ExpressionGraph::function(const std::string& name, std::vector<int> args) {
  Node n;
  n.kind = NodeKind::function;
  n.name = name;
  n.children = std::move(args);
  return intern(std::move(n));
}

int ExpressionGraph::rebuild(const Node& n, std::vector<int> children) {
  if ((n.kind == NodeKind::add || n.kind == NodeKind::mul) && children.size() == 1)
    return children[0];
  Node m;
  m.kind = n.kind;
  m.name = n.name;
  m.value = n.value;
  m.exp_num = n.exp_num;
  m.exp_den = n.exp_den;
  m.children = std::move(children);
  return intern(std::move(m));
}

int ExpressionGraph::substitute(int id, const std::unordered_map<std::string, int>& bound,
                                std::unordered_map<int, int>* memo) {
  const auto cached = memo->find(id);
  if (cached != memo->end()) return cached->second;
  const Node n = nodes_[static_cast<std::size_t>(id)];
  int result = id;
  if (n.kind == NodeKind::symbol) {
    const auto it = bound.find(n.name);
    if (it != bound.end()) result = it->second;
  } else if (!n.children.empty()) {
    std::vector<int> children;
    bool changed = false;
    for (int c : n.children) {
      children.push_back(substitute(c, bound, memo));
      changed = changed || children.back() != c;
    }
    if (changed) result = rebuild(n, std::move(children));
  }
  memo->emplace(id, result);
  return result;
}

int ExpressionGraph::negate(int id) {
  const Node n = nodes_[static_cast<std::size_t>(id)];
  switch (n.kind) {
    case NodeKind::number: return number(-n.value, negated_text(n.name));
    case NodeKind::mul: {
      double c = 1.0;
      std::string exact = "1";
      std::vector<int> factors;
      for (int ch : n.children) {
        const Node& cn = nodes_[static_cast<std::size_t>(ch)];
        if (cn.kind == NodeKind::number) {
          c = cn.value;
          exact = cn.name;
        } else {
          factors.push_back(ch);
        }
      }
      return product(-c, negated_text(exact), std::move(factors));
    }
    case NodeKind::add: {
      Node m;
      m.kind = NodeKind::add;
      for (int ch : n.children) m.children.push_back(negate(ch));
      return intern(std::move(m));
    }
    default: return product(-1.0, "-1", {id});
  }
}

int ExpressionGraph::materialise(Signed s) { return s.sign > 0 ? s.id : negate(s.id); }

int ExpressionGraph::add(const GiNaC::ex& e) { return materialise(convert(e)); }

namespace {
// The double of an exact rational the code will hold; one that overflows or underflows to zero
// (the product of extreme fixed values) cannot be emitted.
double as_double(const GiNaC::numeric& v) {
  const double d = v.to_double();
  if (!std::isfinite(d) || (d == 0.0 && !v.is_zero()))
    throw UnsupportedExpression("a constant beyond the range of double: " + std::to_string(d) +
                                " (from fixed values too large or small)");
  return d;
}
}  // namespace

ExpressionGraph::Signed ExpressionGraph::convert_sum(const GiNaC::ex& e) {
  Node n;
  n.kind = NodeKind::add;
  for (std::size_t i = 0; i < e.nops(); ++i) n.children.push_back(materialise(convert(e.op(i))));
  const int plus = intern(n);
  const int minus = negate(plus);
  // The canonical sign: the one whose node has the smaller key.
  if (nodes_[static_cast<std::size_t>(minus)].key < nodes_[static_cast<std::size_t>(plus)].key)
    return {minus, -1};
  return {plus, 1};
}

ExpressionGraph::Signed ExpressionGraph::convert_product(const GiNaC::ex& e) {
  GiNaC::numeric c = 1;
  std::vector<int> factors;
  for (std::size_t i = 0; i < e.nops(); ++i) {
    const GiNaC::ex f = e.op(i);
    if (GiNaC::is_a<GiNaC::numeric>(f)) {
      const GiNaC::numeric& v = GiNaC::ex_to<GiNaC::numeric>(f);
      if (!v.is_rational())
        throw UnsupportedExpression("not an exact rational number: " + to_text(f));
      c *= v;
      continue;
    }
    const Signed sf = convert(f);
    if (sf.sign < 0) c = -c;
    factors.push_back(sf.id);
  }
  return {product(as_double(c), to_text(c), std::move(factors)), 1};
}

ExpressionGraph::Signed ExpressionGraph::convert_power(const GiNaC::ex& e) {
  const GiNaC::ex exponent = e.op(1);
  if (!GiNaC::is_a<GiNaC::numeric>(exponent) ||
      !GiNaC::ex_to<GiNaC::numeric>(exponent).is_rational())
    throw UnsupportedExpression("power with a non-rational exponent: " + to_text(e));
  const GiNaC::numeric r = GiNaC::ex_to<GiNaC::numeric>(exponent);
  Node n;
  n.kind = NodeKind::power;
  n.exp_num = r.numer().to_long();
  n.exp_den = r.denom().to_long();
  if (n.exp_den != 1 && n.exp_den != 2)
    throw UnsupportedExpression("power with an exponent other than n or n/2: " + to_text(e));
  Signed result{0, 1};
  Signed base = convert(e.op(0));
  if (base.sign < 0 && n.exp_den == 1) {
    result.sign = (n.exp_num % 2 == 0) ? 1 : -1;  // (-b)^n = (-1)^n b^n
  } else {
    base.id = materialise(base);
  }
  n.children.push_back(base.id);
  result.id = intern(std::move(n));
  return result;
}

ExpressionGraph::Signed ExpressionGraph::convert_function(const GiNaC::ex& e) {
  Node n;
  n.kind = NodeKind::function;
  n.name = GiNaC::ex_to<GiNaC::function>(e).get_name();
  if (n.name != "sin" && n.name != "cos" && n.name != "abs")
    throw UnsupportedExpression("function without a C++ translation: " + to_text(e));
  const Signed arg = convert(e.op(0));
  n.children.push_back(arg.id);
  // sin is odd, cos and abs are even.
  const int sign = arg.sign < 0 && n.name == "sin" ? -1 : 1;
  return {intern(std::move(n)), sign};
}

ExpressionGraph::Signed ExpressionGraph::convert(const GiNaC::ex& e) {
  const auto cached = memo_.find(e);
  if (cached != memo_.end()) return cached->second;

  Signed result{0, 1};
  if (GiNaC::is_a<GiNaC::symbol>(e)) {
    Node n;
    n.kind = NodeKind::symbol;
    n.name = GiNaC::ex_to<GiNaC::symbol>(e).get_name();
    result.id = intern(std::move(n));
  } else if (GiNaC::is_a<GiNaC::numeric>(e)) {
    const GiNaC::numeric& v = GiNaC::ex_to<GiNaC::numeric>(e);
    if (!v.is_rational())
      throw UnsupportedExpression("not an exact rational number: " + to_text(e));
    result.id = number(as_double(v), to_text(e));
  } else if (GiNaC::is_a<GiNaC::add>(e)) {
    result = convert_sum(e);
  } else if (GiNaC::is_a<GiNaC::mul>(e)) {
    result = convert_product(e);
  } else if (GiNaC::is_a<GiNaC::power>(e)) {
    result = convert_power(e);
  } else if (GiNaC::is_a<GiNaC::function>(e)) {
    result = convert_function(e);
  } else {
    throw UnsupportedExpression("expression kind without a C++ translation: " + to_text(e));
  }
  memo_.emplace(e, result);
  return result;
}

}  // namespace remora::gen
