# experiments/: scenes as data, and the stratadem command that runs them.
file(GLOB STRATADEM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
add_library(stratadem_app STATIC ${STRATADEM_APP_SOURCES})
target_link_libraries(stratadem_app PUBLIC stratadem_kernels nlohmann_json::nlohmann_json PRIVATE CLI11::CLI11 NLopt::nlopt)
add_executable(stratadem ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
target_link_libraries(stratadem PRIVATE stratadem_app CLI11::CLI11)
if(TARGET stratadem_repro)
  target_link_libraries(stratadem_app PUBLIC stratadem_repro)
endif()
