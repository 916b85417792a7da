#include "form_check.h"

#include <fmt/format.h>

#include <random>
#include <stdexcept>

namespace remora::gen {

using GiNaC::ex;
using GiNaC::matrix;
using GiNaC::numeric;

const OutputProof& FormProof::of(const std::string& output) const {
  for (const OutputProof& p : outputs)
    if (p.output == output) return p;
  throw std::logic_error("no proof of output " + output);
}

namespace {

// Random exact rationals of a fixed generator.
class RationalPoints {
 public:
  explicit RationalPoints(std::uint64_t seed) : rng_(seed) {}
  numeric positive() { return numeric(draw(1, 40), draw(1, 13)); }
  numeric signed_value() {
    const numeric v = positive();
    return draw(0, 1) == 0 ? v : -v;
  }

 private:
  long draw(long lo, long hi) { return std::uniform_int_distribution<long>(lo, hi)(rng_); }
  std::mt19937_64 rng_;
};

// `e` with every subexpression that is a key of `point` replaced by its value: from the top, a
// node found in `point` is replaced whole, any other rebuilt from its mapped children. Unlike
// ex::subs, which scans the whole map on every call, this looks each
// node up once: evaluating a model's entries stays linear in the number of thrusters.
struct AtPoint : GiNaC::map_function {
  explicit AtPoint(const GiNaC::exmap& p) : point(p) {}
  ex operator()(const ex& e) override {
    const auto it = point.find(e);
    return it != point.end() ? it->second : e.map(*this);
  }
  const GiNaC::exmap& point;
};

numeric evaluate(const ex& e, const GiNaC::exmap& point, const std::string& what) {
  AtPoint at(point);
  const ex v = at(e);
  if (!GiNaC::is_a<numeric>(v))
    throw std::logic_error("form check: " + what + " is not a number at the check point");
  return GiNaC::ex_to<numeric>(v);
}

}  // namespace

FormProof prove_against_lagrange(const ModelSymbols& s, const EquationsOfMotion& eom,
                                 const EmittedOutputs& candidate, int points) {
  FormProof proof;
  proof.points = points;
  for (const char* name : {"M", "H", "S", "qddot", "tau_gen"})
    proof.outputs.push_back({name, true, ""});
  auto record = [&proof](const std::string& output, const std::string& entry, int point) {
    for (OutputProof& p : proof.outputs)
      if (p.output == output && p.equal) {
        p.equal = false;
        p.mismatch = fmt::format("{} differs at check point {}", entry, point);
      }
  };

  const std::size_t n = s.tau.size();
  RationalPoints draw(20191204);
  for (int k = 0; k < points; ++k) {
    GiNaC::exmap point;
    for (const auto& p : s.params) point[p] = draw.positive();
    for (int i = 0; i < 3; ++i) point[s.q[i]] = draw.signed_value();
    for (int i = 3; i < 6; ++i) {
      const numeric t = draw.signed_value() / 8;  // |t| < 5.2: angles well inside (-pi, pi)
      point[GiNaC::sin(s.q[i])] = 2 * t / (1 + t * t);
      point[GiNaC::cos(s.q[i])] = (1 - t * t) / (1 + t * t);
    }
    for (int i = 0; i < 6; ++i) {
      point[s.qdot[i]] = draw.signed_value();
      point[s.qddot[i]] = draw.signed_value();
    }
    for (const auto& t : s.tau) point[t] = draw.signed_value();

    // Lagrange's side.
    const auto columns = static_cast<unsigned>(n);
    matrix M(6, 6), H(6, 1), S(6, columns), qddot(6, 1), tau(columns, 1);
    for (unsigned i = 0; i < 6; ++i) {
      for (unsigned j = 0; j < 6; ++j) M(i, j) = evaluate(eom.M(i, j), point, "Lagrange's M");
      H(i, 0) = evaluate(eom.H(i, 0), point, "Lagrange's H");
      for (unsigned j = 0; j < n; ++j) S(i, j) = evaluate(eom.S(i, j), point, "Lagrange's S");
      qddot(i, 0) = point.at(s.qddot[i]);
    }
    for (unsigned j = 0; j < n; ++j) tau(j, 0) = point.at(s.tau[j]);

    // The candidate's side: its intermediates in order, then its outputs.
    GiNaC::exmap at = point;
    for (const Binding& b : candidate.bindings)
      at[b.symbol] = evaluate(b.value, at, "intermediate " + b.symbol.get_name());
    auto value = [&at](const matrix& m, unsigned i, unsigned j, const std::string& what) {
      return evaluate(m(i, j), at, what);
    };
    const matrix force = S.mul(tau).sub(H);  // S tau - H
    const matrix tau_gen = M.mul(qddot).add(H);
    matrix candidate_qddot(6, 1);
    for (unsigned i = 0; i < 6; ++i) candidate_qddot(i, 0) = value(candidate.qddot, i, 0, "qddot");
    const matrix residual = M.mul(candidate_qddot).sub(force);
    const auto differs = [](const numeric& a, const ex& b) { return !(a - b).is_zero(); };
    for (unsigned i = 0; i < 6; ++i) {
      for (unsigned j = 0; j < 6; ++j)
        if (differs(value(candidate.M, i, j, "M"), M(i, j)))
          record("M", fmt::format("M({}, {})", i, j), k);
      if (differs(value(candidate.H, i, 0, "H"), H(i, 0))) record("H", fmt::format("H({})", i), k);
      for (unsigned j = 0; j < n; ++j)
        if (differs(value(candidate.S, i, j, "S"), S(i, j)))
          record("S", fmt::format("S({}, {})", i, j), k);
      if (!residual(i, 0).is_zero())
        record("qddot", fmt::format("row {} of M qddot = S tau - H", i), k);
      if (differs(value(candidate.tau_gen, i, 0, "tau_gen"), tau_gen(i, 0)))
        record("tau_gen", fmt::format("tau_gen({})", i), k);
    }
  }
  return proof;
}

}  // namespace remora::gen
