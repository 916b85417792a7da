// The proof that an emitted form equals Lagrange's equations (lagrange.h): every output, with its
// intermediates, is evaluated in exact rational arithmetic at random points and compared with
// Lagrange's M, H, S there, difference exactly zero. The angles enter only through sin and cos, so
// each is replaced by a rational point of the unit circle, (2t, 1 - t^2) / (1 + t^2), and both
// sides are rational functions of t, the parameters, the velocities, thrusts and accelerations: a
// non-zero difference vanishes only on a lower-dimensional set, which random points miss.
#pragma once

#include <string>
#include <vector>

#include "body_frame.h"
#include "lagrange.h"
#include "symbols.h"

namespace remora::gen {

/// The verdict on one output of EmittedOutputs.
struct OutputProof {
  std::string output;    // "M", "H", "S", "qddot", "tau_gen"
  bool equal = true;     // exactly equal at every point
  std::string mismatch;  // otherwise the first entry and point that differ
};

struct FormProof {
  int points = 0;
  std::vector<OutputProof> outputs;  // M, H, S, qddot, tau_gen
  const OutputProof& of(const std::string& output) const;
};

/// Compares `candidate` with Lagrange's M, H, S (qddot through M qddot = S tau - H, tau_gen with
/// M qddot + H) at `points` random exact points (a fixed seed: the verdict is deterministic).
FormProof prove_against_lagrange(const ModelSymbols& s, const EquationsOfMotion& eom,
                                 const EmittedOutputs& candidate, int points);

}  // namespace remora::gen
