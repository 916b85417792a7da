# Draws in SIMD lanes (header only): the generated model's functions on an xsimd::batch<double>
# whose lanes are a campaign's draws (remora/simd/draw_batch.h). xsimd and Eigen; kept out of the
# control library, which links Eigen and fmt only. Code that uses a batch is compiled for its
# architecture (REMORA_SIMD_FLAGS: AVX2 here) and checks the processor before it runs.
# xsimd's headers only: its CMake package also names xtl, which the batches here do not use.
find_path(XSIMD_INCLUDE_DIR xsimd/xsimd.hpp REQUIRED)
add_library(remora_simd INTERFACE)
target_include_directories(remora_simd INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(remora_simd SYSTEM INTERFACE ${XSIMD_INCLUDE_DIR})
target_link_libraries(remora_simd INTERFACE Eigen3::Eigen)
set(REMORA_SIMD_FLAGS -mavx2 CACHE STRING
    "Flags of the translation units that run the model on SIMD batches (xsimd::avx2)")
