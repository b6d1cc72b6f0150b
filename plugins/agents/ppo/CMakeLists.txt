# PPO on libtorch (autograd backend, parameter storage) and hand-blocked kernels (fast backend).
find_package(Torch 1.13 REQUIRED)
find_package(BLAS REQUIRED)

# The pieces, compiled once for the plugin and its test. Eigen's products go to the BLAS
# (OpenBLAS picks its kernels for the CPU at run time).
add_library(spotter-ppo-internal STATIC kernels.cc gemm.cc gemm_avx512.cc gemm_avx2.cc
                                        gemm_generic.cc net.cc loss.cc torch_backend.cc)
# -O3 lets GCC vectorize the element-wise kernels (one clone per instruction set); sqrt sets no
# errno, so it vectorizes too; no FMA contraction, so every clone computes the same numbers.
set_source_files_properties(kernels.cc PROPERTIES COMPILE_OPTIONS
                            "-O3;-fno-math-errno;-ffp-contract=off")
# The products of the MLP passes (gemm.h), once per instruction set; gemm.cc picks one at run time,
# so the plugin runs on any x86-64. FMA contraction is on where the CPU has FMA.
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
target_link_libraries(spotter-ppo-internal PUBLIC spotter_core torch BLAS::BLAS
                      PRIVATE spotter_warnings)
target_compile_definitions(spotter-ppo-internal PUBLIC EIGEN_USE_BLAS)

spotter_add_plugin(ppo KIND agent SOURCES ppo.cc LIBRARIES spotter-ppo-internal)
spotter_add_plugin_test(ppo KIND agent SOURCES ppo_test.cc LIBRARIES spotter-ppo-internal)
