# repro/: analysis of snapshots, ensembles and studies (issue 5 fills this in).
add_library(stratadem_repro STATIC
  bond_band.cpp bonded_blocks.cpp breach.cpp ensemble.cpp error_vs_time.cpp fault_band.cpp horizons.cpp metrics.cpp
  statistics.cpp)
target_link_libraries(stratadem_repro PUBLIC stratadem_core Eigen3::Eigen nlohmann_json::nlohmann_json)
