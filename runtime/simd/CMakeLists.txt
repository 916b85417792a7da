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
set(REMORA_SIMD_FLAGS -mavx2 -ffp-contract=off CACHE STRING
    "Flags of the translation units that run the model on SIMD batches (xsimd::avx2)")
set(REMORA_SIMD_AVX512_FLAGS -mavx512f -mfma -ffp-contract=off CACHE STRING
    "Flags of the translation units that run the model on 8-lane batches (xsimd::avx512f)")
# GCC 12 warns of its own avx512fintrin.h (the rounding intrinsics' _mm512_undefined_pd) as
# maybe uninitialized when xsimd's AVX-512 floor and round inline them.
function(remora_simd_avx512_warnings target)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
endfunction()
