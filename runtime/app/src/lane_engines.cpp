// The choice of a lane engine for the processor (closed_loop_lanes.h make_lane_substeps),
// compiled without the SIMD flags so that it runs on any processor.
#include "remora/app/lane_engines.h"

namespace remora {

bool processor_has_avx2() noexcept {
#ifdef REMORA_LANES_AVX2
  return __builtin_cpu_supports("avx2") != 0;
#else
  return false;
#endif
}

template <class Model>
std::unique_ptr<LaneSubsteps<Model>> make_lane_substeps() {
#ifdef REMORA_LANES_AVX2
  if (processor_has_avx2()) return avx2_lane_substeps(Model{});
#endif
  return nullptr;
}

template std::unique_ptr<LaneSubsteps<micro_auv::Model>> make_lane_substeps<micro_auv::Model>();
template std::unique_ptr<LaneSubsteps<bluerov2_heavy::Model>>
make_lane_substeps<bluerov2_heavy::Model>();

}  // namespace remora
