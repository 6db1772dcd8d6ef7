# Test suites. Every tests/<suite>/test_*.cpp becomes one GoogleTest executable
# (suite_name), discovered into ctest. Scene and command-line tests register themselves
# in tests/<suite>/tests.cmake when present.
include(GoogleTest)
set(CFDDEM_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(CFDDEM_INPUTS_DIR ${CMAKE_SOURCE_DIR}/inputs)

function(cfddem_add_gtest suite src)
  get_filename_component(name ${src} NAME_WE)
  set(target ${suite}_${name})
  add_executable(${target} ${src} ${ARGN})
  target_link_libraries(${target} PRIVATE GTest::gtest GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
      CFDDEM_TEST_DATA_DIR="${CFDDEM_TEST_DATA_DIR}"
      CFDDEM_INPUTS_DIR="${CFDDEM_INPUTS_DIR}"
      CFDDEM_BINARY_DIR="${CMAKE_BINARY_DIR}"
      CFDDEM_LMP="$<IF:$<TARGET_EXISTS:lmp_cfddem>,${CMAKE_BINARY_DIR}/lmp_cfddem,>")
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
                       WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/tests
                       PROPERTIES ENVIRONMENT
                       "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
endfunction()

set(CFDDEM_TEST_ENV
    "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")

file(GLOB _coupler_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/coupler/test_*.cpp)
foreach(src ${_coupler_tests})
  cfddem_add_gtest(coupler ${src})
  get_filename_component(name ${src} NAME_WE)
  # the solver internals, and the benchmark's comparison variants (coupler/research) that
  # the solver tests measure
  target_link_libraries(coupler_${name} PRIVATE cfddem::coupler_research)
endforeach()

if(CFDDEM_BUILD_LAMMPS_PACKAGE)
  file(GLOB _lammps_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lammps/test_*.cpp)
  # The shared helpers (tests/lammps/helpers), compiled once for all the LAMMPS-side tests.
  file(GLOB _lammps_helpers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lammps/helpers/*.cpp)
  add_library(cfddem_lammps_test_helpers STATIC ${_lammps_helpers})
  target_link_libraries(cfddem_lammps_test_helpers PUBLIC GTest::gtest cfddem::lammps cfddem::coupler)
  target_include_directories(cfddem_lammps_test_helpers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lammps
                             ${CMAKE_SOURCE_DIR}/lammps-package/src)
  target_compile_definitions(cfddem_lammps_test_helpers PRIVATE
      CFDDEM_LMP="$<IF:$<TARGET_EXISTS:lmp_cfddem>,${CMAKE_BINARY_DIR}/lmp_cfddem,>")
  foreach(src ${_lammps_tests})
    cfddem_add_gtest(lammps ${src})
    get_filename_component(name ${src} NAME_WE)
    target_link_libraries(lammps_${name} PRIVATE cfddem_lammps_test_helpers cfddem::lammps cfddem::coupler)
    target_include_directories(lammps_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/lammps
                               ${CMAKE_SOURCE_DIR}/lammps-package/src)
    add_dependencies(lammps_${name} lmp_cfddem)
  endforeach()
  # The style-case driver: its case-file parser, and a relink (so a new discovery of its
  # tests) when a case file is added or changed.
  if(TARGET lammps_test_style_cases)
    target_sources(lammps_test_style_cases PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/lammps/style_case_format.cpp)
    file(GLOB _style_cases CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lammps/style_cases/*.case)
    set_property(TARGET lammps_test_style_cases APPEND PROPERTY LINK_DEPENDS ${_style_cases})
  endif()
endif()

file(GLOB _suite_cmake CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/tests.cmake)
foreach(f ${_suite_cmake})
  include(${f})
endforeach()
