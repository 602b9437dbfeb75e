# kernels/: everything that runs per particle or per contact, as Kokkos kernels over Views.
file(GLOB STRATADEM_KERNEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(stratadem_kernels STATIC ${STRATADEM_KERNEL_SOURCES})
target_include_directories(stratadem_kernels PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(stratadem_kernels PUBLIC stratadem_core stratadem_options Kokkos::kokkos)
