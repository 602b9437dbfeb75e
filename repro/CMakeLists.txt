# repro/: analysis of snapshots, ensembles and studies (issue 5 fills this in).
file(GLOB STRATADEM_REPRO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(STRATADEM_REPRO_SOURCES)
  add_library(stratadem_repro STATIC ${STRATADEM_REPRO_SOURCES})
  target_link_libraries(stratadem_repro PUBLIC stratadem_core Eigen3::Eigen nlohmann_json::nlohmann_json)
endif()
