# core/: host-side model (no Kokkos kernels), one folder per concern: spec/ (the typed scene), scene/ (its
# TOML reader and particle files), io/ (HDF5, checkpoints, files, provenance), geometry/ (packing,
# deposition, cells), render/ (figures), lab/ (fits of the rock laboratory's curves).
add_library(stratadem_core STATIC
  geometry/deposition.cpp geometry/packing.cpp
  io/atomic_file.cpp io/checkpoint_io.cpp io/hdf5_util.cpp io/provenance.cpp io/snapshot_io.cpp io/text_file.cpp
  lab/lab_fit.cpp
  render/cairo_draw.cpp render/render.cpp render/strain_map.cpp
  scene/particle_file.cpp scene/scene_keys.cpp scene/scene_reader.cpp scene/toml_table.cpp)
add_dependencies(stratadem_core stratadem_revision)
target_include_directories(stratadem_core PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
# Kokkos is private: only io/provenance.cpp asks it for the backend; no core header includes it.
target_link_libraries(stratadem_core
  PUBLIC stratadem_options
  PRIVATE Kokkos::kokkos tomlplusplus::tomlplusplus HDF5::HDF5 Eigen3::Eigen nlohmann_json::nlohmann_json PkgConfig::CAIRO)
