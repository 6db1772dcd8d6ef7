# The LAMMPS package: styles (src/), registration, lmp_cfddem, library examples.
file(GLOB CFDDEM_STYLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cfddem_lammps SHARED ${CFDDEM_STYLE_SOURCES})
add_library(cfddem::lammps ALIAS cfddem_lammps)
# The version string cfddem_version() reports is the project's.
set_property(SOURCE src/cfddem_register.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             CFDDEM_VERSION_STRING="${PROJECT_VERSION}")
set_target_properties(cfddem_lammps PROPERTIES EXPORT_NAME lammps)
target_include_directories(cfddem_lammps
  PUBLIC  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# The internal LAMMPS headers of the source tree serve this build (and the tests that include
# src/) only. Installed, cfddem::lammps carries just LAMMPS::lammps: cfddem_register() takes
# the handle of an instance of the liblammps the package was built against.
target_link_libraries(cfddem_lammps
  PUBLIC  $<BUILD_INTERFACE:cfddem::lammps_internal> LAMMPS::lammps
  PRIVATE cfddem::coupler)
target_compile_options(cfddem_lammps PRIVATE -Wall -Wextra -Wno-unused-parameter)
# The batch loops of pair gran/jkr/bond (gran_jkr_bond_batch.h) vectorise only when sqrt need
# not set errno and the compiler may evaluate both sides of a choice (no floating-point traps
# are enabled; neither option changes a result).
set_source_files_properties(src/pair_gran_jkr_bond.cpp PROPERTIES COMPILE_OPTIONS
                            "-fno-math-errno;-fno-trapping-math")
set_target_properties(cfddem_lammps PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

add_executable(lmp_cfddem main/lmp_cfddem.cpp)
target_link_libraries(lmp_cfddem PRIVATE cfddem::lammps)
set_target_properties(lmp_cfddem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Library-call examples (C and Python); run by ctest.
add_executable(library_example_c examples/library_example.c)
target_link_libraries(library_example_c PRIVATE cfddem::lammps LAMMPS::lammps MPI::MPI_C)
set_target_properties(library_example_c PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/examples)
