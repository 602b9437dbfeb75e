# repro/: host-only analysis of snapshots, ensembles and studies; reads files, never runs the model.
add_library(stratadem_repro STATIC
  bond_band.cpp bonded_blocks.cpp breach.cpp cover_faults.cpp cover_faults_run.cpp ensemble.cpp error_vs_time.cpp
  fault_band.cpp horizons.cpp metrics.cpp interface_slip.cpp interface_slip_run.cpp metrics_file.cpp onlap.cpp
  run_analysis.cpp run_files.cpp run_summary.cpp statistics.cpp track_file.cpp trishear.cpp trishear_fit.cpp)
target_link_libraries(stratadem_repro PUBLIC stratadem_core Eigen3::Eigen nlohmann_json::nlohmann_json NLopt::nlopt)
