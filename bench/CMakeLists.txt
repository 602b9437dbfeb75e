find_package(benchmark REQUIRED)
file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(_srcs)
  add_executable(stratadem_bench ${_srcs})
  target_link_libraries(stratadem_bench PRIVATE stratadem_scenes benchmark::benchmark)
  # the FaultFold benchmarks run a scene file of the source tree
  target_compile_definitions(stratadem_bench PRIVATE STRATADEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
