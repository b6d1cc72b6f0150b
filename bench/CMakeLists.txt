# Benchmarks: plain command-line programs without timing assertions, always built with -O2.

# cartpole_bench: the cartpole plugin (ODE) against Gymnasium's bare equations in C++. It loads
# the plugin at run time from the build's plugin folder, so it depends on that target.
add_executable(cartpole_bench cartpole_bench.cc)
target_link_libraries(cartpole_bench PRIVATE spotter_core spotter_warnings)
target_compile_options(cartpole_bench PRIVATE -O2)
add_dependencies(cartpole_bench spotter-env-cartpole)
