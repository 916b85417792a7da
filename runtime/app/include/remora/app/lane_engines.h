// The built-in vehicles' lane engines (closed_loop_lanes.h), one per SIMD architecture: each is
// compiled for its architecture and must run only where the processor has it
// (make_lane_substeps checks).
#pragma once

#include <memory>

#include "bluerov2_heavy/model.hpp"
#include "micro_auv/model.hpp"
#include "remora/app/closed_loop_lanes.h"

namespace remora {

/// The AVX2 engines (4 lanes), lanes_avx2.cpp. Call only on a processor with AVX2.
std::unique_ptr<LaneSubsteps<micro_auv::Model>> avx2_lane_substeps(micro_auv::Model);
std::unique_ptr<LaneSubsteps<bluerov2_heavy::Model>> avx2_lane_substeps(bluerov2_heavy::Model);

/// Whether this processor runs AVX2 code.
bool processor_has_avx2() noexcept;

}  // namespace remora
