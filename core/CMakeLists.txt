# core/: host-side model (no Kokkos kernels): scene spec and reader, geometry, I/O, provenance, figures.
file(GLOB STRATADEM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(stratadem_core STATIC ${STRATADEM_CORE_SOURCES})
add_dependencies(stratadem_core stratadem_revision)
target_include_directories(stratadem_core PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
# Kokkos is private: only provenance.cpp asks it for the backend; no core header includes it.
target_link_libraries(stratadem_core
  PUBLIC stratadem_options
  PRIVATE Kokkos::kokkos tomlplusplus::tomlplusplus HDF5::HDF5 Eigen3::Eigen nlohmann_json::nlohmann_json PkgConfig::CAIRO)
