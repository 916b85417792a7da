#include "printer.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace remora::gen {

std::string scalar_literal(double v) { return fmt::format("Scalar({:.17g})", v); }

namespace {

// "Natural" order for display: digit runs compare as numbers, so _tmp9 < _tmp10.
bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) &&
        std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t i2 = i, j2 = j;
      while (i2 < a.size() && std::isdigit(static_cast<unsigned char>(a[i2]))) ++i2;
      while (j2 < b.size() && std::isdigit(static_cast<unsigned char>(b[j2]))) ++j2;
      const std::string na = a.substr(i, i2 - i), nb = b.substr(j, j2 - j);
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = i2;
      j = j2;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

// The text with its calls spelled `std::abs(`, `std::sqrt(`, `std::sin(`, `std::cos(`: the key
// terms and factors are ordered by. The emitted calls are unqualified (the model's namespace
// declares `using std::abs;` ...), and the order of a sum's terms fixes its rounding, so the
// order must not depend on the spelling.
std::string ordering_key(const std::string& text) {
  static constexpr std::array<const char*, 4> kCalls = {"abs(", "sqrt(", "sin(", "cos("};
  std::string key;
  key.reserve(text.size() + 16);
  for (std::size_t i = 0; i < text.size(); ++i) {
    const bool boundary =
        i == 0 || !(std::isalnum(static_cast<unsigned char>(text[i - 1])) || text[i - 1] == '_' ||
                    text[i - 1] == '.' || text[i - 1] == ':');
    if (boundary)
      for (const char* call : kCalls)
        if (text.compare(i, std::char_traits<char>::length(call), call) == 0) {
          key += "std::";
          break;
        }
    key += text[i];
  }
  return key;
}

struct Text {
  std::string s;
  long ops = 0;
};

// Sorts texts by natural_less of their ordering keys, each key computed once.
void sort_by_ordering_key(std::vector<Text>& texts) {
  std::vector<std::pair<std::string, Text>> keyed;
  keyed.reserve(texts.size());
  for (Text& t : texts) keyed.emplace_back(ordering_key(t.s), std::move(t));
  std::sort(keyed.begin(), keyed.end(),
            [](const auto& a, const auto& b) { return natural_less(a.first, b.first); });
  for (std::size_t i = 0; i < keyed.size(); ++i) texts[i] = std::move(keyed[i].second);
}

class Printer {
 public:
  Printer(const ExpressionGraph& g, const CsePlan& plan, const SymbolText& symbol_text,
          const FunctionText& function_text, std::set<std::string>& used)
      : g_(g), plan_(plan), symbol_text_(symbol_text), function_text_(function_text), used_(used) {}

  // The expression of node `id`; a temporary is referenced by name unless `define` is set.
  Text print(int id, bool define = false) {
    const auto t = plan_.temporary_of.find(id);
    if (t != plan_.temporary_of.end() && !define) return {"_tmp" + std::to_string(t->second), 0};
    const Node& n = g_.node(id);
    switch (n.kind) {
      case NodeKind::symbol: used_.insert(n.name); return {symbol_text_(n.name), 0};
      case NodeKind::number: return {scalar_literal(n.value), 0};
      case NodeKind::add: return print_add(n);
      case NodeKind::mul: return print_mul(n, /*absorb_sign=*/false).text;
      case NodeKind::power: return print_power(n);
      case NodeKind::function: {
        const Node& operand = g_.node(n.children.at(0));
        if (function_text_ && operand.kind == NodeKind::symbol) {
          std::string given = function_text_(n.name, operand.name);
          if (!given.empty()) return {std::move(given), 1};
        }
        Text arg = print(n.children.at(0));
        return {n.name + "(" + arg.s + ")", arg.ops + 1};
      }
    }
    throw std::logic_error("unreachable node kind");
  }

 private:
  bool inline_node(int id) const { return !plan_.is_temporary(id); }

  // A factor inside a product: sums are parenthesised.
  Text factor(int id) {
    Text t = print(id);
    if (inline_node(id) && g_.node(id).kind == NodeKind::add) t.s = "(" + t.s + ")";
    return t;
  }

  // Terms are shown in natural order of their text, positive ones first (the canonical key order
  // that CSE uses is deterministic but reads as random).
  Text print_add(const Node& n) {
    struct Term {
      bool negative;
      Text text;
      std::string key;  // ordering_key(text.s)
    };
    std::vector<Term> terms;
    for (int c : n.children) {
      const Node& cn = g_.node(c);
      if (inline_node(c) && cn.kind == NodeKind::mul) {
        MulText m = print_mul(cn, /*absorb_sign=*/true);
        terms.push_back({m.negative, m.text, {}});
      } else if (cn.kind == NodeKind::number && cn.value < 0) {
        terms.push_back({true, {scalar_literal(-cn.value), 0}, {}});
      } else {
        terms.push_back({false, print(c), {}});
      }
      terms.back().key = ordering_key(terms.back().text.s);
    }
    std::sort(terms.begin(), terms.end(), [](const Term& a, const Term& b) {
      if (a.negative != b.negative) return !a.negative;
      return natural_less(a.key, b.key);
    });
    Text out;
    for (std::size_t i = 0; i < terms.size(); ++i) {
      const Term& t = terms[i];
      if (i == 0) {
        out.s = t.negative ? "-" + t.text.s : t.text.s;
        out.ops += t.text.ops + (t.negative ? 1 : 0);
      } else {
        out.s += (t.negative ? " - " : " + ") + t.text.s;
        out.ops += t.text.ops + 1;
      }
    }
    return out;
  }

  struct MulText {
    Text text;
    bool negative = false;
  };

  // A product: numeric coefficient, numerator factors, and factors with negative integer
  // exponents gathered into one denominator. With absorb_sign, a negative coefficient is left
  // for the caller (a sum) to print as a subtraction.
  MulText print_mul(const Node& n, bool absorb_sign) {
    double coefficient = 1.0;
    std::vector<Text> numerator, denominator;
    for (int c : n.children) {
      const Node& cn = g_.node(c);
      if (cn.kind == NodeKind::number) {
        coefficient *= cn.value;
      } else if (inline_node(c) && cn.kind == NodeKind::power && cn.exp_num < 0) {
        denominator.push_back(power_text(cn, -cn.exp_num, cn.exp_den));
      } else {
        numerator.push_back(factor(c));
      }
    }
    MulText out;
    const bool negative = coefficient < 0;
    out.negative = absorb_sign && negative;
    const double magnitude = negative ? -coefficient : coefficient;
    sort_by_ordering_key(numerator);
    sort_by_ordering_key(denominator);
    std::vector<Text> parts;
    if (magnitude != 1.0 || numerator.empty()) parts.push_back({scalar_literal(magnitude), 0});
    for (auto& t : numerator) parts.push_back(t);
    Text& r = out.text;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      r.s += (i == 0 ? "" : " * ") + parts[i].s;
      r.ops += parts[i].ops + (i == 0 ? 0 : 1);
    }
    if (!absorb_sign && negative) {
      r.s = "-" + r.s;  // unary minus on the magnitude
      r.ops += 1;
    }
    if (!denominator.empty()) {
      Text d;
      for (std::size_t i = 0; i < denominator.size(); ++i) {
        d.s += (i == 0 ? "" : " * ") + denominator[i].s;
        d.ops += denominator[i].ops + (i == 0 ? 0 : 1);
      }
      const bool wrap = denominator.size() > 1 || d.s.find(' ') != std::string::npos;
      r.s += " / " + (wrap ? "(" + d.s + ")" : d.s);
      r.ops += d.ops + 1;
    }
    return out;
  }

  // base^(num/den) for num > 0, den in {1, 2}: products and sqrt.
  Text power_text(const Node& n, long num, long den) {
    Text base = print(n.children.at(0));
    const bool compound = inline_node(n.children[0]) &&
                          g_.node(n.children[0]).kind != NodeKind::symbol &&
                          g_.node(n.children[0]).kind != NodeKind::number &&
                          g_.node(n.children[0]).kind != NodeKind::function;
    const std::string b = compound ? "(" + base.s + ")" : base.s;
    Text out{"", base.ops};
    long whole = den == 1 ? num : (num - 1) / 2;
    for (long i = 0; i < whole; ++i) {
      out.s += (i == 0 ? "" : " * ") + b;
      if (i > 0) ++out.ops;
    }
    if (den == 2) {
      out.s += (whole == 0 ? "" : " * ") + std::string("sqrt(") + base.s + ")";
      out.ops += 1 + (whole == 0 ? 0 : 1);
    }
    return out;
  }

  Text print_power(const Node& n) {
    if (n.exp_num > 0) return power_text(n, n.exp_num, n.exp_den);
    Text d = power_text(n, -n.exp_num, n.exp_den);
    const bool wrap = d.s.find(' ') != std::string::npos;
    return {"Scalar(1) / " + (wrap ? "(" + d.s + ")" : d.s), d.ops + 1};
  }

  const ExpressionGraph& g_;
  const CsePlan& plan_;
  const SymbolText& symbol_text_;
  const FunctionText& function_text_;
  std::set<std::string>& used_;
};

// Operations of a node as a tree (every shared subtree counted again), memoised per node.
long tree_ops(const ExpressionGraph& g, int id, std::unordered_map<int, long>& memo) {
  const auto it = memo.find(id);
  if (it != memo.end()) return it->second;
  const Node& n = g.node(id);
  long ops = 0;
  switch (n.kind) {
    case NodeKind::symbol:
    case NodeKind::number: break;
    case NodeKind::add:
    case NodeKind::mul: ops = static_cast<long>(n.children.size()) - 1; break;
    case NodeKind::power: {
      const long k = n.exp_num < 0 ? -n.exp_num : n.exp_num;
      ops = (n.exp_den == 1 ? k - 1 : (k - 1) / 2 + 1) + (n.exp_num < 0 ? 1 : 0);
      break;
    }
    case NodeKind::function: ops = 1; break;
  }
  for (int c : n.children) ops += tree_ops(g, c, memo);
  memo.emplace(id, ops);
  return ops;
}

}  // namespace

PrintedBlock print_block(const ExpressionGraph& graph, const CsePlan& plan,
                         const std::vector<Assignment>& outputs, const SymbolText& symbol_text,
                         const FunctionText& function_text) {
  PrintedBlock block;
  Printer printer(graph, plan, symbol_text, function_text, block.used_symbols);
  for (std::size_t k = 0; k < plan.temporaries.size(); ++k) {
    Text t = printer.print(plan.temporaries[k], /*define=*/true);
    block.temporaries.push_back({fmt::format("_tmp{}", k), t.s});
    block.ops_after_cse += t.ops;
  }
  std::unordered_map<int, long> memo;
  for (const Assignment& a : outputs) {
    Text t = printer.print(a.node);
    block.assignments.push_back({a.target, t.s});
    block.ops_after_cse += t.ops;
    block.ops_before_cse += tree_ops(graph, a.raw_node, memo);
  }
  return block;
}

}  // namespace remora::gen
