# experiments/: scenes as data (the TOML folders), and the stratadem command that runs them, one layer
# per folder (docs/architecture.md): runtime <- scenes <- rocklab, studies <- commands <- main.cpp.
# Each library links only the layers below it that it uses.

# runtime/: run directory, progress, stage clock, thermo log, the process spawner and the Python scripts
add_library(stratadem_runtime STATIC
  runtime/child_process.cpp runtime/engine_progress.cpp runtime/interrupt.cpp runtime/progress.cpp runtime/python_script.cpp runtime/run_directory.cpp
  runtime/stage_clock.cpp runtime/thermo_log.cpp)
target_link_libraries(stratadem_runtime PUBLIC stratadem_kernels)

# scenes/: building a scene, a generic run, the fault-fold experiment, a run's checkpoints, one run of a scene file
add_library(stratadem_scenes STATIC
  scenes/fault_fold.cpp scenes/generic_run.cpp scenes/run_checkpoint.cpp scenes/scene_builder.cpp scenes/scene_run.cpp)
target_link_libraries(stratadem_scenes PUBLIC stratadem_runtime stratadem_repro)

# rocklab/: the virtual rock laboratory (sample, walls, gauge, loading, tests, repose, report, calibration)
add_library(stratadem_rocklab STATIC
  rocklab/calibrate.cpp rocklab/gauge.cpp rocklab/loading.cpp rocklab/report.cpp rocklab/repose.cpp
  rocklab/sample.cpp rocklab/tests.cpp rocklab/walls.cpp)
target_link_libraries(stratadem_rocklab PUBLIC stratadem_scenes nlohmann_json::nlohmann_json PRIVATE NLopt::nlopt)

# studies/: the stability study's cases and runs; the ensemble runner (members, ranks, statistics)
add_library(stratadem_studies STATIC
  studies/ensemble_ranks.cpp studies/ensemble_runner.cpp studies/ensemble_scheduler.cpp studies/stability_cases.cpp
  studies/error_time_study.cpp studies/stability_run.cpp)
target_link_libraries(stratadem_studies PUBLIC stratadem_scenes nlohmann_json::nlohmann_json)

# commands/: one file per subcommand, and the CLI that dispatches them
add_library(stratadem_app STATIC
  commands/analyse.cpp commands/cli.cpp commands/ensemble.cpp commands/lab.cpp commands/render.cpp commands/run.cpp
  commands/study_error_time.cpp commands/study_stability.cpp commands/trishear.cpp
  commands/interface_slip.cpp commands/cover_faults.cpp)
target_link_libraries(stratadem_app PUBLIC stratadem_rocklab stratadem_studies nlohmann_json::nlohmann_json
  PRIVATE CLI11::CLI11)

add_executable(stratadem main.cpp)
target_link_libraries(stratadem PRIVATE stratadem_app CLI11::CLI11)
