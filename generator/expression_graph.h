// A canonical, hash-consed expression graph built from GiNaC expressions.
//
// GiNaC orders the operands of sums and products by hashes that move with address-space
// randomisation and with symbol serial numbers (docs/model.md, "The generator": the same input
// gives the same bytes), so nothing of GiNaC's iteration order may reach the emitted text. Each
// node here gets a canonical key computed from its kind, its name or value and the keys of its
// children only (commutative operands sorted by key); CSE and printing visit operands in key order,
// so the output depends on the mathematics alone.
#pragma once

#include <ginac/ginac.h>

#include <cstdint>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

namespace remora::gen {

enum class NodeKind { symbol, number, add, mul, power, function };

struct Node {
  NodeKind kind;
  std::string name;    // symbol name, function name, or the exact number ("1/2")
  double value = 0.0;  // numbers only
  long exp_num = 1;    // powers only: exponent exp_num/exp_den
  long exp_den = 1;
  std::vector<int> children;  // add/mul: operands in key order; power: {base}; function: args
  std::uint64_t key = 0;      // canonical structural key
};

/// Thrown when an expression holds something the printer cannot turn into C++; the message
/// prints the offending subexpression.
class UnsupportedExpression : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ExpressionGraph {
 public:
  /// Interns an expression and returns its node id.
  int add(const GiNaC::ex& e);
  const Node& node(int id) const { return nodes_.at(static_cast<std::size_t>(id)); }
  std::size_t size() const { return nodes_.size(); }

  // Node builders for rewriting passes (factoring); children are given as node ids.
  int number(double value, const std::string& exact);
  int symbol(const std::string& name);
  int product(double coefficient, const std::string& coefficient_exact, std::vector<int> factors);
  int sum(std::vector<int> terms);
  int power(int base, long exponent);
  int function(const std::string& name, std::vector<int> args);
  /// A node like `n` (kind, name, exponent) with its children replaced.
  int rebuild(const Node& n, std::vector<int> children);
  /// Node `id` with every symbol named in `bound` replaced by the node it maps to; the nodes of
  /// the bound values are shared, not copied (memo caches per `bound`).
  int substitute(int id, const std::unordered_map<std::string, int>& bound,
                 std::unordered_map<int, int>* memo);

 private:
  // GiNaC may store a sum a - b as -(b - a) depending on its term order, so the sign of a sum
  // is not canonical. Each sum is interned in whichever of its two signs has the smaller key, and
  // the conversion carries the sign to the parent: the expression equals sign * node(id).
  struct Signed {
    int id;
    int sign;
  };
  Signed convert(const GiNaC::ex& e);
  // convert() of each kind of expression: a sum, a product, a power, a function call.
  Signed convert_sum(const GiNaC::ex& e);
  Signed convert_product(const GiNaC::ex& e);
  Signed convert_power(const GiNaC::ex& e);
  Signed convert_function(const GiNaC::ex& e);
  int materialise(Signed s);  // a node equal to sign * node(id)
  int negate(int id);
  int intern(Node n);
  std::vector<Node> nodes_;
  std::unordered_map<std::uint64_t, int> by_key_;
  std::map<GiNaC::ex, Signed, GiNaC::ex_is_less> memo_;  // a cache only: never iterated
};

}  // namespace remora::gen
