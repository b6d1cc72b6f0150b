# Shared by the actor-critic agent plugins (ppo, a2c, trpo); a static library, not a plugin: the
# flat actor-critic network and its hand-written forward, backward and forward-mode passes
# (net.h, with the products of gemm.h and the element-wise kernels of kernels.h), acting with its
# outputs (policy.h), Adam and gradient clipping (adam.h), RMSprop (rmsprop.h), GAE (gae.h),
# running statistics (running_stats.h), the on-policy rollout buffer (rollout.h), a2c and trpo's
# acting step (acting.h) and the
# checkpoint file (state_file.h). Torch-free; its tests are in ppo_test.cc (against libtorch),
# a2c_test.cc and trpo_test.cc.
# Eigen's products go to the BLAS (OpenBLAS picks its kernels for the CPU at run time).
find_package(BLAS REQUIRED)
add_library(spotter-agent-common STATIC kernels.cc gemm.cc gemm_avx512.cc gemm_avx2.cc
                                        gemm_generic.cc net.cc policy.cc gae.cc acting.cc)
# -O3 lets GCC vectorize the element-wise kernels (one clone per instruction set); sqrt sets no
# errno, so it vectorizes too; no FMA contraction, so every clone computes the same numbers.
set_source_files_properties(kernels.cc PROPERTIES COMPILE_OPTIONS
                            "-O3;-fno-math-errno;-ffp-contract=off")
# The products of the MLP passes (gemm.h), once per instruction set; gemm.cc picks one at run time,
# so the plugins run on any x86-64. FMA contraction is on where the CPU has FMA.
# (Elsewhere all three are the portable code.)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  set_source_files_properties(gemm_avx512.cc PROPERTIES COMPILE_OPTIONS
    "-O3;-mavx512f;-mavx512dq;-mavx512bw;-mavx512vl;-mavx2;-mfma;-ffp-contract=fast")
  set_source_files_properties(gemm_avx2.cc PROPERTIES COMPILE_OPTIONS
                              "-O3;-mavx2;-mfma;-ffp-contract=fast")
else()
  set_source_files_properties(gemm_avx512.cc gemm_avx2.cc PROPERTIES COMPILE_OPTIONS "-O3")
endif()
set_source_files_properties(gemm_generic.cc PROPERTIES COMPILE_OPTIONS "-O3")
target_include_directories(spotter-agent-common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(spotter-agent-common PUBLIC spotter_core BLAS::BLAS PRIVATE spotter_warnings)
target_compile_definitions(spotter-agent-common PUBLIC EIGEN_USE_BLAS)
