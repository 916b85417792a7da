// The built-in vehicles' lane engines on AVX2 (4 lanes of doubles): compiled with
// REMORA_SIMD_FLAGS, run only on a processor that has AVX2 (make_lane_substeps checks it in
// lane_engines.cpp, compiled without them). Nothing here is called outside an engine.
#include <xsimd/xsimd.hpp>

#include <array>
#include <memory>
#include <optional>

#include "bluerov2_heavy/model.hpp"
#include "micro_auv/model.hpp"
#include "remora/app/lane_engines.h"
#include "remora/simd/plant_lanes.h"

namespace remora {

namespace {

using Avx2 = xsimd::batch<double, xsimd::avx2>;

/// Model's substeps on AVX2 lanes; Trig its EulerTrig<Avx2>.
template <class Model, class Trig>
class Avx2LaneSubsteps final : public LaneSubsteps<Model> {
 public:
  static constexpr std::size_t kLanes = simd::kLanes<Avx2>;
  std::size_t lanes() const noexcept override { return kLanes; }
  void set_params(std::size_t lane, const typename Model::Params& params) override {
    params_.at(lane) = params;
    prepared_.reset();
  }
  void run(const LaneSubstepInput<Model::num_thrusters>* in, LaneSubstepOutput* out) override {
    if (!prepared_)
      prepared_.emplace(simd::params_of_draws<Avx2, Model::template ParamsT>(params_));
    simd::exponential_substep_lanes<Trig, Avx2>(*prepared_, in, out);
  }

 private:
  std::array<typename Model::Params, kLanes> params_{};
  std::optional<typename Model::template PreparedParamsT<Avx2>> prepared_;
};

}  // namespace

std::unique_ptr<LaneSubsteps<micro_auv::Model>> avx2_lane_substeps(micro_auv::Model) {
  return std::make_unique<Avx2LaneSubsteps<micro_auv::Model, micro_auv::EulerTrig<Avx2>>>();
}
std::unique_ptr<LaneSubsteps<bluerov2_heavy::Model>> avx2_lane_substeps(bluerov2_heavy::Model) {
  return std::make_unique<
      Avx2LaneSubsteps<bluerov2_heavy::Model, bluerov2_heavy::EulerTrig<Avx2>>>();
}

}  // namespace remora
