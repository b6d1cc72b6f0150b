# PPO on libtorch (autograd backend, parameter storage) and Eigen over OpenBLAS (fast backend).
find_package(Torch 1.13 REQUIRED)
find_package(BLAS REQUIRED)

# The pieces, compiled once for the plugin and its test. Eigen's products go to the BLAS
# (OpenBLAS picks its kernels for the CPU at run time).
add_library(spotter-ppo-internal STATIC kernels.cc net.cc loss.cc torch_backend.cc)
# -O3 lets GCC vectorize the element-wise kernels (one clone per instruction set); sqrt sets no
# errno, so it vectorizes too; no FMA contraction, so every clone computes the same numbers.
set_source_files_properties(kernels.cc PROPERTIES COMPILE_OPTIONS
                            "-O3;-fno-math-errno;-ffp-contract=off")
target_link_libraries(spotter-ppo-internal PUBLIC spotter_core torch BLAS::BLAS
                      PRIVATE spotter_warnings)
target_compile_definitions(spotter-ppo-internal PUBLIC EIGEN_USE_BLAS)

spotter_add_plugin(ppo KIND agent SOURCES ppo.cc LIBRARIES spotter-ppo-internal)
spotter_add_plugin_test(ppo KIND agent SOURCES ppo_test.cc LIBRARIES spotter-ppo-internal)
