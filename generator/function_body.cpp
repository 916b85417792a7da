#include "function_body.h"

#include <fmt/format.h>

#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include "common_operands.h"
#include "cse.h"
#include "expression_graph.h"
#include "factoring.h"
#include "line_breaking.h"
#include "parameter_hoisting.h"
#include "printer.h"

namespace remora::gen {

namespace {

// One output entry: the C++ lvalue it is assigned to and its node.
struct Entry {
  std::size_t output;  // index into FunctionSpec::outputs
  Assignment assignment;
};

// GiNaC expression -> graph node, raw and factored. A bound intermediate (body_frame.h) is
// lowered once, and every expression that names it shares its node.
class Lowering {
 public:
  Lowering(bool factor, const std::vector<Binding>& bindings) : factoring_(graph), factor_(factor) {
    for (const Binding& b : bindings) {
      memo_.clear();  // the memo is valid for one set of bound names only
      const int node = graph.substitute(graph.add(b.value), bound_, &memo_);
      bound_.emplace(b.symbol.get_name(), node);
    }
    memo_.clear();
  }
  Assignment operator()(std::string target, const GiNaC::ex& e) {
    const int raw = graph.substitute(graph.add(e), bound_, &memo_);
    return {std::move(target), factor_ ? factoring_.factor(raw) : raw, raw};
  }
  ExpressionGraph graph;

 private:
  Factoring factoring_;
  bool factor_;
  std::unordered_map<std::string, int> bound_;
  std::unordered_map<int, int> memo_;
};

// The entries of a function's outputs in the order the body computes them: row by row, the upper
// triangle only of a symmetric output.
std::vector<Entry> lower(Lowering& lowering, const FunctionSpec& f) {
  std::vector<Entry> entries;
  for (std::size_t k = 0; k < f.outputs.size(); ++k) {
    const OutputShape& o = f.outputs[k];
    if (o.returned) {
      entries.push_back({k, lowering("const Scalar " + o.name, o.values(0, 0))});
      continue;
    }
    for (unsigned i = 0; i < o.rows; ++i)
      for (unsigned j = o.symmetric ? i : 0; j < o.cols; ++j) {
        const std::string target = o.cols == 1 ? fmt::format("{}_({})", o.name, i)
                                               : fmt::format("{}_({}, {})", o.name, i, j);
        entries.push_back({k, lowering(target, o.values(i, j))});
      }
  }
  return entries;
}

SymbolText symbol_text_of(const ModelSymbols& s, const FunctionSpec& f) {
  const Argument* p = f.argument(ArgumentRole::parameters);
  const Argument* tau = f.argument(ArgumentRole::thrusts);
  const Argument* a = f.argument(ArgumentRole::accelerations);
  return [&s, p, tau, a, name = f.name](const std::string& symbol) -> std::string {
    if (DerivedValues::is_derived(symbol)) {
      if (p == nullptr) throw std::logic_error(name + " reads derived values but takes none");
      return "d." + DerivedValues::field(DerivedValues::index_of(symbol));
    }
    const SymbolInfo& info = s.info().at(symbol);
    switch (info.role) {
      case SymbolRole::coordinate: return symbol;
      case SymbolRole::velocity: return symbol + "_r";
      case SymbolRole::acceleration:
        if (a == nullptr) throw std::logic_error(name + " reads accelerations but takes none");
        return fmt::format("{}({})", a->name, info.index);
      case SymbolRole::thrust:
        if (tau == nullptr) throw std::logic_error(name + " reads thrusts but takes none");
        return fmt::format("{}({})", tau->name, info.index);
      case SymbolRole::parameter:
        if (p == nullptr) throw std::logic_error(name + " reads parameters but takes none");
        return "p." + symbol.substr(2);
    }
    return symbol;
  };
}

FunctionBody print_body(const ExpressionGraph& graph, const ModelSymbols& s, const FunctionSpec& f,
                        const std::vector<Entry>& entries) {
  std::vector<int> roots;
  std::vector<Assignment> assignments;
  for (const Entry& e : entries) {
    roots.push_back(e.assignment.node);
    assignments.push_back(e.assignment);
  }
  const CsePlan plan = eliminate_common_subexpressions(graph, roots);
  // sin and cos of an Euler angle are read from the caller's `trig` (EulerTrig in model.hpp).
  const Argument* trig = f.argument(ArgumentRole::trig);
  bool uses_trig = false;
  FunctionText trig_text;
  if (trig != nullptr)
    trig_text = [&s, trig, &uses_trig](const std::string& function, const std::string& symbol) {
      if (function != "sin" && function != "cos") return std::string();
      for (int i = 3; i < 6; ++i)
        if (s.q[i].get_name() == symbol) {
          uses_trig = true;
          return fmt::format("{}.{}_{}", trig->name, function, symbol);
        }
      return std::string();
    };
  const PrintedBlock block = print_block(graph, plan, assignments, symbol_text_of(s, f), trig_text);

  std::string out;
  auto line = [&out](std::size_t indent, const std::string& text) {
    out += std::string(indent, ' ') + text + "\n";
  };
  auto statement = [&out](std::size_t indent, const std::string& text) {
    out += break_statement(indent, text) + "\n";
  };

  // The inputs the expressions read, in coordinate order; the velocities relative to the water.
  const Argument* q = f.argument(ArgumentRole::coordinates);
  const Argument* qdot = f.argument(ArgumentRole::velocities);
  const Argument* current = f.argument(ArgumentRole::current);
  std::vector<std::string> inputs;
  bool uses_q = false, uses_qdot = false, uses_current = false, uses_tau = false, uses_p = false;
  for (int i = 0; i < 6; ++i) {
    const std::string name = s.q[i].get_name();
    if (block.used_symbols.count(name) == 0) continue;
    if (q == nullptr) throw std::logic_error(f.name + " reads " + name + " but takes no q");
    inputs.push_back(fmt::format("const Scalar {} = {}({});", name, q->name, i));
    uses_q = true;
  }
  for (int i = 0; i < 6; ++i) {
    const std::string name = s.qdot[i].get_name();
    if (block.used_symbols.count(name) == 0) continue;
    if (qdot == nullptr) throw std::logic_error(f.name + " reads " + name + " but takes no qdot");
    uses_qdot = true;
    if (i < 3) {
      if (current == nullptr)
        throw std::logic_error(f.name + " reads " + name + " but takes no current");
      inputs.push_back(fmt::format("const Scalar {}_r = {}({}) - {}({});  // relative, eq. (28)",
                                   name, qdot->name, i, current->name, i));
      uses_current = true;
    } else {
      inputs.push_back(fmt::format("const Scalar {}_r = {}({});", name, qdot->name, i));
    }
  }
  for (const auto& t : s.tau)
    if (block.used_symbols.count(t.get_name()) != 0) uses_tau = true;
  bool uses_qddot = false;
  for (const auto& a : s.qddot)
    if (block.used_symbols.count(a.get_name()) != 0) uses_qddot = true;
  bool uses_raw = false, uses_derived = false;
  for (const auto& name : block.used_symbols) {
    if (DerivedValues::is_derived(name))
      uses_derived = true;
    else if (s.info().at(name).role == SymbolRole::parameter)
      uses_raw = true;
  }
  uses_p = uses_raw || uses_derived;
  const Argument* prepared = f.argument(ArgumentRole::parameters);
  if (uses_raw)
    inputs.insert(inputs.begin(),
                  fmt::format("const Params<Scalar>& p = {}.params();", prepared->name));
  if (uses_derived)
    inputs.insert(inputs.begin() + (uses_raw ? 1 : 0),
                  fmt::format("const DerivedParams<Scalar>& d = {}.derived();", prepared->name));

  for (const Argument& a : f.arguments) {
    bool used = true;
    switch (a.role) {
      case ArgumentRole::parameters: used = uses_p; break;
      case ArgumentRole::coordinates: used = uses_q; break;
      case ArgumentRole::velocities: used = uses_qdot; break;
      case ArgumentRole::current: used = uses_current; break;
      case ArgumentRole::thrusts: used = uses_tau; break;
      case ArgumentRole::accelerations: used = uses_qddot; break;
      case ArgumentRole::trig: used = uses_trig; break;
      case ArgumentRole::output: used = true; break;
    }
    if (!used) line(2, fmt::format("static_cast<void>({});", a.name));
  }
  for (const auto& i : inputs) statement(2, i);
  line(2, fmt::format("// Intermediate terms ({})", block.temporaries.size()));
  for (const auto& t : block.temporaries) statement(2, t);

  std::size_t k = 0;
  for (std::size_t n = 0; n < f.outputs.size(); ++n) {
    const OutputShape& o = f.outputs[n];
    const std::size_t indent = o.returned ? 2 : 4;
    if (!o.returned) {
      line(2, fmt::format("if ({} != nullptr) {{", o.name));
      line(4, fmt::format("{}<Scalar>& {}_ = *{};", type_name(o.type), o.name, o.name));
    }
    for (; k < entries.size() && entries[k].output == n; ++k)
      statement(indent, block.assignments[k]);
    if (o.symmetric) {
      line(indent, fmt::format("// Lower triangle: {} is symmetric.", o.name));
      for (unsigned i = 0; i < o.rows; ++i)
        for (unsigned j = 0; j < i; ++j)
          line(indent, fmt::format("{0}_({1}, {2}) = {0}_({2}, {1});", o.name, i, j));
    }
    if (o.returned) line(indent, "return " + o.name + ";");
    if (!o.returned) line(2, "}");
  }
  if (!out.empty() && out.back() == '\n') out.pop_back();
  return FunctionBody{out, block.ops_before_cse, block.ops_after_cse, block.temporaries.size()};
}

}  // namespace

namespace {

// The body of prepare(p): every derived value from the parameters, with its own CSE pool; and
// each derived value's expression in full, for its doc comment.
void print_prepare(const ExpressionGraph& graph, const DerivedValues& derived, ModelBodies* out) {
  const SymbolText params_text = [](const std::string& symbol) { return "p." + symbol.substr(2); };
  std::vector<Assignment> assignments;
  std::vector<int> roots;
  for (std::size_t k = 0; k < derived.nodes.size(); ++k) {
    assignments.push_back({"d." + DerivedValues::field(k), derived.nodes[k], derived.nodes[k]});
    roots.push_back(derived.nodes[k]);
  }
  const CsePlan plan = eliminate_common_subexpressions(graph, roots);
  const PrintedBlock block = print_block(graph, plan, assignments, params_text);
  const PrintedBlock full = print_block(graph, CsePlan{}, assignments, params_text);

  std::string text;
  if (block.used_symbols.empty()) text += "  static_cast<void>(p);\n";
  text += "  DerivedParams<Scalar> d;\n";
  text += fmt::format("  // Intermediate terms ({})\n", block.temporaries.size());
  for (const auto& t : block.temporaries) text += break_statement(2, t) + "\n";
  for (const auto& a : block.assignments) text += break_statement(2, a) + "\n";
  text += "  return d;";
  out->prepare =
      FunctionBody{text, block.ops_before_cse, block.ops_after_cse, block.temporaries.size()};
  for (const std::string& a : full.assignments) {
    // "d.cN = expression;" -> "expression"
    const std::size_t eq = a.find(" = ");
    out->derived_expressions.push_back(a.substr(eq + 3, a.size() - eq - 4));
  }
}

}  // namespace

ModelBodies print_function_bodies(const ModelSymbols& symbols,
                                  const std::vector<FunctionSpec>& functions,
                                  const std::vector<Binding>& bindings, bool factor_sums) {
  Lowering lowering(factor_sums, bindings);
  std::vector<std::vector<Entry>> entries;
  entries.reserve(functions.size());
  for (const FunctionSpec& f : functions) entries.push_back(lower(lowering, f));

  // What the parameters alone decide is computed once, by prepare (parameter_hoisting.h).
  std::unordered_set<std::string> parameter_names;
  for (const auto& p : symbols.params) parameter_names.insert(p.get_name());
  DerivedValues derived;
  {
    std::vector<int> roots;
    for (const auto& list : entries)
      for (const Entry& e : list) roots.push_back(e.assignment.node);
    roots = hoist_parameters(lowering.graph, std::move(roots), parameter_names, &derived);
    std::size_t k = 0;
    for (auto& list : entries)
      for (Entry& e : list) e.assignment.node = roots[k++];
  }

  // Common operand pairs over every output of every function at once, so that an output (M in
  // mass_matrix and in dynamics, say) is the same expression wherever it is emitted.
  std::vector<int> roots;
  for (const auto& list : entries)
    for (const Entry& e : list) roots.push_back(e.assignment.node);
  roots = extract_common_operands(lowering.graph, std::move(roots));
  std::size_t k = 0;
  for (auto& list : entries)
    for (Entry& e : list) e.assignment.node = roots[k++];

  ModelBodies bodies;
  for (std::size_t i = 0; i < functions.size(); ++i)
    bodies.functions.push_back(
        print_body(lowering.graph, symbols, with_euler_trig(functions[i]), entries[i]));
  print_prepare(lowering.graph, derived, &bodies);
  return bodies;
}

}  // namespace remora::gen
