# cfddem_coupler: the porous power-law fluid solver. No LAMMPS dependency.
# Sources are picked up by folder: src/<area>/*.cpp; public headers in include/cfddem/.
file(GLOB_RECURSE CFDDEM_COUPLER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# Shared, so that libcfddem_lammps.so, lmp_cfddem and programs of other DEM codes share one
# copy, in the build tree as when installed. The public headers use neither Eigen nor FFTW:
# both are private, and a program linking cfddem::coupler needs neither. MPI (the distributed
# grid, src/parallel) is private too.
add_library(cfddem_coupler SHARED ${CFDDEM_COUPLER_SOURCES})
add_library(cfddem::coupler ALIAS cfddem_coupler)
# The version string the libraries report is the project's.
set_property(SOURCE src/core/version.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             CFDDEM_VERSION_STRING="${PROJECT_VERSION}")
set_target_properties(cfddem_coupler PROPERTIES
  EXPORT_NAME coupler
  VERSION ${PROJECT_VERSION}
  # Before 1.0 every minor version may change the ABI.
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(cfddem_coupler
  PUBLIC  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cfddem_coupler PRIVATE Eigen3::Eigen FFTW3::fftw3 FFTW3::fftw3f FFTW3::fftw3_mpi MPI::MPI_CXX)
target_compile_features(cfddem_coupler PUBLIC cxx_std_17)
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

# For the tests and benchmarks that reach behind the public headers into src/ (solver
# internals, which include Eigen and FFTW headers). Never installed.
add_library(cfddem_coupler_internal INTERFACE)
add_library(cfddem::coupler_internal ALIAS cfddem_coupler_internal)
target_include_directories(cfddem_coupler_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(cfddem_coupler_internal INTERFACE
  cfddem_coupler Eigen3::Eigen FFTW3::fftw3 FFTW3::fftw3f FFTW3::fftw3_mpi MPI::MPI_CXX)

# The solver variants only the solver benchmark and the solver tests use (research/README.md):
# built apart from the shipped library, never installed.
file(GLOB CFDDEM_COUPLER_RESEARCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/research/*.cpp)
add_library(cfddem_coupler_research STATIC ${CFDDEM_COUPLER_RESEARCH_SOURCES})
add_library(cfddem::coupler_research ALIAS cfddem_coupler_research)
target_include_directories(cfddem_coupler_research PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/research)
target_link_libraries(cfddem_coupler_research PUBLIC cfddem::coupler_internal)
target_compile_options(cfddem_coupler_research PRIVATE -Wall -Wextra)
