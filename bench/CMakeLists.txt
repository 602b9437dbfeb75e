find_package(benchmark REQUIRED)
add_executable(stratadem_bench
  bench_fault_fold.cpp bench_lammps.cpp bench_models.cpp bench_pack.cpp bench_step.cpp fault_fold_state.cpp
  kernel_profile.cpp step_timer.cpp)
# kernels for the Step benchmarks; experiments/scenes (not the CLI) for FaultFold, which runs a real scene
target_link_libraries(stratadem_bench PRIVATE stratadem_scenes benchmark::benchmark)
# the FaultFold benchmarks run a scene file of the source tree
target_compile_definitions(stratadem_bench PRIVATE STRATADEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
