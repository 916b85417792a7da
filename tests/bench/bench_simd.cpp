// The generated model per draw, one draw at a time against the draws in the lanes of one SIMD
// register (remora/simd/draw_batch.h), in one run: `dynamics` (M + H + S) and
// `forward_dynamics` of four draws in one AVX2 register (remora_bench_simd) or eight in one
// AVX-512 register (remora_bench_simd_avx512, this file compiled with REMORA_SIMD_AVX512), each
// draw with its own parameters and state. The batch runs with the C library's sines and cosines
// lane by lane (bit for bit the scalar results) and with xsimd's vectorised ones. Each
// iteration computes all the draws, one after another or as one batch; the counter `per_draw`
// is the time per draw. Ratios of the medians are printed at the end.
//
//   ./build/tests/bench/remora_bench_simd --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <cstdio>

#include "bench/ratio_reporter.h"
#include "bench/simd_model_bench.h"

namespace {

#ifdef REMORA_SIMD_AVX512
using Arch = xsimd::avx512f;
bool processor_has_arch() { return xsimd::available_architectures().avx512f != 0; }
#else
using Arch = xsimd::avx2;
bool processor_has_arch() { return xsimd::available_architectures().avx2 != 0; }
#endif
using Batch = xsimd::batch<double, Arch>;
constexpr std::size_t kLanes = remora::simd::kLanes<Batch>;

}  // namespace

int main(int argc, char** argv) {
  namespace rb = remora::bench;
  if (!processor_has_arch()) {
    std::printf("%s: this processor has no %s; nothing measured\n", argv[0], Arch::name());
    return 0;
  }
  // Registered here, after the check: no code of this file runs before it.
  benchmark::RegisterBenchmark("scalar_dynamics", &rb::scalar_dynamics<kLanes>);
  benchmark::RegisterBenchmark("simd_dynamics_library_trig", &rb::simd_dynamics<Batch, false>);
  benchmark::RegisterBenchmark("simd_dynamics_xsimd_trig", &rb::simd_dynamics<Batch, true>);
  benchmark::RegisterBenchmark("scalar_forward_dynamics", &rb::scalar_forward_dynamics<kLanes>);
  benchmark::RegisterBenchmark("simd_forward_dynamics_library_trig",
                               &rb::simd_forward_dynamics<Batch, false>);
  benchmark::RegisterBenchmark("simd_forward_dynamics_xsimd_trig",
                               &rb::simd_forward_dynamics<Batch, true>);
  rb::run_with_ratios(&argc, argv,
                      {{"simd_dynamics_library_trig", "scalar_dynamics"},
                       {"simd_dynamics_xsimd_trig", "scalar_dynamics"},
                       {"simd_forward_dynamics_library_trig", "scalar_forward_dynamics"},
                       {"simd_forward_dynamics_xsimd_trig", "scalar_forward_dynamics"}});
  benchmark::Shutdown();
  return 0;
}
