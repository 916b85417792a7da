#include "function_body.h"

#include <fmt/format.h>

#include <set>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include "common_operands.h"
#include "cse.h"
#include "expression_graph.h"
#include "factoring.h"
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

// The reference a pointer output's body writes through: "M_" for M.
std::string local_name(const OutputShape& o) { return o.name + "_"; }

// The entries of a function's outputs in the order the body computes them: row by row, the upper
// triangle only of a symmetric output.
std::vector<Entry> lower(Lowering& lowering, const FunctionSpec& f) {
  std::vector<Entry> entries;
  for (std::size_t k = 0; k < f.outputs.size(); ++k) {
    const OutputShape& o = f.outputs[k];
    if (o.returned) {
      entries.push_back({k, lowering(o.name, o.values(0, 0))});
      continue;
    }
    for (unsigned i = 0; i < o.rows; ++i)
      for (unsigned j = o.symmetric ? i : 0; j < o.cols; ++j) {
        const std::string target = o.cols == 1 ? fmt::format("{}({})", local_name(o), i)
                                               : fmt::format("{}({}, {})", local_name(o), i, j);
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

// sin and cos of an Euler angle are read from the caller's `trig` (EulerTrig in model.hpp);
// *used says whether any was. No FunctionText when f takes no trig.
FunctionText trig_text_of(const ModelSymbols& s, const FunctionSpec& f, bool* used) {
  const Argument* trig = f.argument(ArgumentRole::trig);
  if (trig == nullptr) return {};
  return [&s, trig, used](const std::string& function, const std::string& symbol) {
    if (function != "sin" && function != "cos") return std::string();
    for (int i = 3; i < 6; ++i)
      if (s.q[i].get_name() == symbol) {
        *used = true;
        return fmt::format("{}.{}_{}", trig->name, function, symbol);
      }
    return std::string();
  };
}

// Which arguments a printed block reads, by role.
struct Reads {
  bool q = false, qdot = false, current = false, tau = false, qddot = false;
  bool raw_params = false, derived_params = false, trig = false;
};

template <typename Symbols>
bool reads_any(const std::set<std::string>& used, const Symbols& symbols) {
  for (const auto& x : symbols)
    if (used.count(x.get_name()) != 0) return true;
  return false;
}

// The coordinates the block reads, in coordinate order: const Scalar x = q(0);
void coordinate_inputs(const ModelSymbols& s, const FunctionSpec& f, const PrintedBlock& block,
                       std::vector<BodyInput>* inputs, Reads* reads) {
  const Argument* q = f.argument(ArgumentRole::coordinates);
  for (int i = 0; i < 6; ++i) {
    const std::string name = s.q[i].get_name();
    if (block.used_symbols.count(name) == 0) continue;
    if (q == nullptr) throw std::logic_error(f.name + " reads " + name + " but takes no q");
    inputs->push_back({"Scalar", name, fmt::format("{}({})", q->name, i)});
    reads->q = true;
  }
}

// The velocities the block reads, relative to the water (equations.md §3, eq. 28): the linear
// ones less the current, the angular ones as they are.
void velocity_inputs(const ModelSymbols& s, const FunctionSpec& f, const PrintedBlock& block,
                     std::vector<BodyInput>* inputs, Reads* reads) {
  const Argument* qdot = f.argument(ArgumentRole::velocities);
  const Argument* current = f.argument(ArgumentRole::current);
  for (int i = 0; i < 6; ++i) {
    const std::string name = s.qdot[i].get_name();
    if (block.used_symbols.count(name) == 0) continue;
    if (qdot == nullptr) throw std::logic_error(f.name + " reads " + name + " but takes no qdot");
    reads->qdot = true;
    if (i >= 3) {
      inputs->push_back({"Scalar", name + "_r", fmt::format("{}({})", qdot->name, i)});
      continue;
    }
    if (current == nullptr)
      throw std::logic_error(f.name + " reads " + name + " but takes no current");
    inputs->push_back({"Scalar", name + "_r",
                       fmt::format("{}({}) - {}({})", qdot->name, i, current->name, i),
                       /*relative=*/true});
    reads->current = true;
  }
}

// The parameters the block reads, first: the raw ones as p, the derived ones as d.
void parameter_inputs(const ModelSymbols& s, const FunctionSpec& f, const PrintedBlock& block,
                      std::vector<BodyInput>* inputs, Reads* reads) {
  for (const auto& name : block.used_symbols) {
    if (DerivedValues::is_derived(name))
      reads->derived_params = true;
    else if (s.info().at(name).role == SymbolRole::parameter)
      reads->raw_params = true;
  }
  const Argument* prepared = f.argument(ArgumentRole::parameters);
  std::vector<BodyInput> first;
  if (reads->raw_params) first.push_back({"Params<Scalar>&", "p", prepared->name + ".params()"});
  if (reads->derived_params)
    first.push_back({"DerivedParams<Scalar>&", "d", prepared->name + ".derived()"});
  inputs->insert(inputs->begin(), first.begin(), first.end());
}

// The arguments the body reads nothing of, in signature order.
std::vector<std::string> unused_arguments(const FunctionSpec& f, const Reads& r) {
  std::vector<std::string> unused;
  for (const Argument& a : f.arguments) {
    bool used = true;
    switch (a.role) {
      case ArgumentRole::parameters: used = r.raw_params || r.derived_params; break;
      case ArgumentRole::coordinates: used = r.q; break;
      case ArgumentRole::velocities: used = r.qdot; break;
      case ArgumentRole::current: used = r.current; break;
      case ArgumentRole::thrusts: used = r.tau; break;
      case ArgumentRole::accelerations: used = r.qddot; break;
      case ArgumentRole::trig: used = r.trig; break;
      case ArgumentRole::output: used = true; break;
    }
    if (!used) unused.push_back(a.name);
  }
  return unused;
}

// Each output's printed assignments (entries and block.assignments run in parallel), and the
// lower triangle of a symmetric one.
std::vector<OutputBody> output_bodies(const FunctionSpec& f, const std::vector<Entry>& entries,
                                      const PrintedBlock& block) {
  std::vector<OutputBody> outputs;
  std::size_t k = 0;
  for (std::size_t n = 0; n < f.outputs.size(); ++n) {
    const OutputShape& o = f.outputs[n];
    OutputBody out{
        o.name, o.returned ? "" : local_name(o), type_name(o.type), o.returned, o.symmetric, {},
        {}};
    for (; k < entries.size() && entries[k].output == n; ++k)
      out.assignments.push_back(block.assignments[k]);
    if (o.symmetric)
      for (unsigned i = 0; i < o.rows; ++i)
        for (unsigned j = 0; j < i; ++j)
          out.mirrored.push_back({fmt::format("{}({}, {})", out.local, i, j),
                                  fmt::format("{}({}, {})", out.local, j, i)});
    outputs.push_back(std::move(out));
  }
  return outputs;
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
  Reads reads;
  const PrintedBlock block =
      print_block(graph, plan, assignments, symbol_text_of(s, f), trig_text_of(s, f, &reads.trig));

  FunctionBody body;
  coordinate_inputs(s, f, block, &body.inputs, &reads);
  velocity_inputs(s, f, block, &body.inputs, &reads);
  reads.tau = reads_any(block.used_symbols, s.tau);
  reads.qddot = reads_any(block.used_symbols, s.qddot);
  parameter_inputs(s, f, block, &body.inputs, &reads);
  body.unused_arguments = unused_arguments(f, reads);
  body.temporaries = block.temporaries;
  body.outputs = output_bodies(f, entries, block);
  body.ops_before_cse = block.ops_before_cse;
  body.ops_after_cse = block.ops_after_cse;
  return body;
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

  FunctionBody& prepare = out->prepare;
  if (block.used_symbols.empty()) prepare.unused_arguments.emplace_back("p");
  prepare.temporaries = block.temporaries;
  prepare.outputs.push_back(
      {"d", "", "DerivedParams", /*returned=*/true, /*symmetric=*/false, block.assignments, {}});
  prepare.ops_before_cse = block.ops_before_cse;
  prepare.ops_after_cse = block.ops_after_cse;
  for (const Statement& a : full.assignments) out->derived_expressions.push_back(a.rhs);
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
