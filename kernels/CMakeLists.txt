# kernels/: everything that runs per particle or per contact, as Kokkos kernels over Views.
add_library(stratadem_kernels STATIC
  bonds.cpp diagnostics.cpp energy.cpp energy_budget.cpp engine.cpp engine_checkpoint.cpp forces.cpp
  guard_domain.cpp integrator.cpp lammps_export.cpp neighbour_list.cpp particles.cpp state.cpp time_step.cpp)
target_include_directories(stratadem_kernels PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(stratadem_kernels PUBLIC stratadem_core stratadem_options Kokkos::kokkos)
