# cfddem_coupler: the porous power-law fluid solver. No LAMMPS dependency.
# Sources are picked up by folder: src/<area>/*.cpp; public headers in include/cfddem/.
file(GLOB_RECURSE CFDDEM_COUPLER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cfddem_coupler ${CFDDEM_COUPLER_SOURCES})
add_library(cfddem::coupler ALIAS cfddem_coupler)
target_include_directories(cfddem_coupler
  PUBLIC  ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cfddem_coupler PUBLIC Eigen3::Eigen FFTW3::fftw3 FFTW3::fftw3f)
target_compile_options(cfddem_coupler PRIVATE -Wall -Wextra)
# Floating-point operations never trap (the IEEE default, non-stop arithmetic): lets the
# compiler turn the selects of the per-particle kernels (fast_math.h, drag laws) into vector
# blends. Values are unchanged (no reassociation, no contraction beyond the default).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(cfddem_coupler PRIVATE -fno-trapping-math)
endif()

file(GLOB CFDDEM_COUPLER_EXAMPLES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/examples/*.cpp)
foreach(src ${CFDDEM_COUPLER_EXAMPLES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(coupler_${name} ${src})
  target_link_libraries(coupler_${name} PRIVATE cfddem::coupler)
endforeach()
