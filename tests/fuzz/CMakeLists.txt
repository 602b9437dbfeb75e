# libFuzzer targets for the two readers of user input (docs/robustness.md#fuzzing). Configured only with
# -DSTRATADEM_ENABLE_FUZZ=ON and clang (the `fuzz` preset; scripts/fuzz installs clang-14 and runs them).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "STRATADEM_ENABLE_FUZZ needs clang for libFuzzer (found ${CMAKE_CXX_COMPILER_ID}): "
                      "configure with the `fuzz` preset, or -DCMAKE_CXX_COMPILER=clang++-14 (scripts/fuzz installs it)")
endif()
set(STRATADEM_FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzz target runs in its ctest test")

# The readers and toml++ (header-only here, so that its parsing is instrumented too), without Kokkos,
# HDF5 or the rest of core: they need none of it.
add_library(stratadem_fuzz_readers STATIC ${CMAKE_SOURCE_DIR}/core/scene/scene_reader.cpp
  ${CMAKE_SOURCE_DIR}/core/scene/scene_keys.cpp ${CMAKE_SOURCE_DIR}/core/scene/toml_table.cpp
  ${CMAKE_SOURCE_DIR}/core/scene/particle_file.cpp)
target_include_directories(stratadem_fuzz_readers
  PUBLIC ${CMAKE_SOURCE_DIR} PRIVATE $<TARGET_PROPERTY:tomlplusplus::tomlplusplus,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_features(stratadem_fuzz_readers PUBLIC cxx_std_17)
target_compile_options(stratadem_fuzz_readers PUBLIC -g -fno-omit-frame-pointer
  -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
target_link_options(stratadem_fuzz_readers PUBLIC -fsanitize=fuzzer,address,undefined)

# Seed corpora: every scene and particle file of the repository (copied at configure time).
file(GLOB_RECURSE _scene_seeds ${CMAKE_SOURCE_DIR}/experiments/*.toml ${CMAKE_SOURCE_DIR}/tests/data/*.toml
     ${CMAKE_SOURCE_DIR}/tests/fuzz/regressions/scene/*)
file(GLOB_RECURSE _particle_seeds ${CMAKE_SOURCE_DIR}/experiments/*.csv ${CMAKE_SOURCE_DIR}/tests/data/*.csv
     ${CMAKE_SOURCE_DIR}/tests/fuzz/regressions/particle_file/*)

foreach(target scene_parser particle_file)
  add_executable(fuzz_${target} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE stratadem_fuzz_readers)
  set(_seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds_${target})
  file(REMOVE_RECURSE ${_seeds})
  if(target STREQUAL "scene_parser")
    file(COPY ${_scene_seeds} DESTINATION ${_seeds})
    set(_dict ${CMAKE_CURRENT_SOURCE_DIR}/scene.dict)
  else()
    file(COPY ${_particle_seeds} DESTINATION ${_seeds})
    set(_dict ${CMAKE_CURRENT_SOURCE_DIR}/particle_file.dict)
  endif()
  # corpus_<target> collects what the fuzzer finds interesting (kept between runs); findings go to
  # findings_<target>/ (crash-*, timeout-*, oom-*): add each to tests/fuzz/regressions/ once fixed
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus_${target} ${CMAKE_CURRENT_BINARY_DIR}/findings_${target})
  add_test(NAME fuzz_${target}
    COMMAND fuzz_${target} -max_total_time=${STRATADEM_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
            -max_len=16384 -dict=${_dict} -print_final_stats=1
            -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/findings_${target}/
            ${CMAKE_CURRENT_BINARY_DIR}/corpus_${target} ${_seeds}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  math(EXPR _limit "${STRATADEM_FUZZ_SECONDS} + 120")
  set_tests_properties(fuzz_${target} PROPERTIES TIMEOUT ${_limit} LABELS fuzz)
endforeach()
