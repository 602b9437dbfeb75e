# core/: host-side model (no Kokkos kernels): scene spec and reader, geometry, I/O, provenance, figures.
add_library(stratadem_core STATIC
  atomic_file.cpp cairo_draw.cpp checkpoint_io.cpp deposition.cpp hdf5_util.cpp lab_fit.cpp packing.cpp
  particle_file.cpp provenance.cpp render.cpp scene_keys.cpp scene_reader.cpp snapshot_io.cpp strain_map.cpp text_file.cpp
  toml_table.cpp)
add_dependencies(stratadem_core stratadem_revision)
target_include_directories(stratadem_core PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
# Kokkos is private: only provenance.cpp asks it for the backend; no core header includes it.
target_link_libraries(stratadem_core
  PUBLIC stratadem_options
  PRIVATE Kokkos::kokkos tomlplusplus::tomlplusplus HDF5::HDF5 Eigen3::Eigen nlohmann_json::nlohmann_json PkgConfig::CAIRO)
