find_package(GTest REQUIRED)
include(GoogleTest)
# One executable per test folder; each test is discovered and run by ctest.
foreach(dir unit physics scenes lab robustness)
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(_srcs)
    add_executable(test_${dir} ${_srcs} ${CMAKE_CURRENT_SOURCE_DIR}/kokkos_main.cpp)
    target_link_libraries(test_${dir} PRIVATE stratadem_app GTest::gtest GTest::gmock)
    target_compile_definitions(test_${dir} PRIVATE
      STRATADEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}" STRATADEM_BINARY="$<TARGET_FILE:stratadem>")
    add_dependencies(test_${dir} stratadem)
    gtest_discover_tests(test_${dir} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60
                         PROPERTIES ENVIRONMENT "OMP_PROC_BIND=false")
  endif()
endforeach()
# A real `mpirun -n 2 stratadem ensemble` (tests/scenes/test_ensemble_mpirun.cpp), only where mpirun exists:
# the ensemble needs no MPI library (it reads OMPI_COMM_WORLD_* from the environment), only the launcher.
find_program(STRATADEM_MPIEXEC NAMES mpirun mpiexec DOC "MPI launcher for the mpirun ensemble test")
if(STRATADEM_MPIEXEC AND TARGET test_scenes)
  target_compile_definitions(test_scenes PRIVATE STRATADEM_MPIEXEC="${STRATADEM_MPIEXEC}")
endif()
# The analysis scripts' own tests (tests/scripts/; python3 and its numpy, h5py and matplotlib come from scripts/setup).
file(GLOB _script_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_*.py)
foreach(_t ${_script_tests})
  get_filename_component(_name ${_t} NAME_WE)
  add_test(NAME scripts.${_name} COMMAND /usr/bin/python3 ${_t})
endforeach()
# The Python package scripts/python/stratadem against a real run, under pytest (python3-pytest from scripts/setup).
add_test(NAME python.stratadem_package
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(python.stratadem_package PROPERTIES
  ENVIRONMENT "STRATADEM_BINARY=$<TARGET_FILE:stratadem>;STRATADEM_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
# `cmake --install` of this build into a temporary prefix, and runs from it (tests/install/check_install.sh).
add_test(NAME install.prefix COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.sh ${CMAKE_BINARY_DIR})
# snapshots.xdmf and frames.xdmf opened in ParaView's own Python; skipped where ParaView is absent (.ci/run installs it).
add_test(NAME paraview.xdmf
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/paraview/run_check.sh $<TARGET_FILE:stratadem> ${CMAKE_SOURCE_DIR})
set_tests_properties(paraview.xdmf PROPERTIES SKIP_RETURN_CODE 77)
# The layering rules of docs/architecture.md over the source tree, and the check's own test on planted violations.
add_test(NAME layering COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/check_layers.py ${CMAKE_SOURCE_DIR})
add_test(NAME layering.self_test COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/check_layers.py --self-test)
