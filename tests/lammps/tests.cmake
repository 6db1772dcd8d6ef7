# ctest entries of the LAMMPS side that are not GoogleTest executables: the library-call
# examples, lmp_cfddem's command line (-h, -restart2data), the demo and the bonded-shear scene.
# Included from tests/CMakeLists.txt; add mpirun entries in their own section below.
if(NOT CFDDEM_BUILD_LAMMPS_PACKAGE)
  return()
endif()

set(_lmp ${CMAKE_BINARY_DIR}/lmp_cfddem)
set(_inputs ${CMAKE_SOURCE_DIR}/inputs)

# ---- library-call examples (C and Python) -------------------------------------------------
add_test(NAME lammps_library_example_c COMMAND library_example_c)
add_test(NAME lammps_library_example_py
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/lammps-package/examples/library_example.py
                 $<TARGET_FILE:cfddem_lammps>)
set_tests_properties(lammps_library_example_c lammps_library_example_py PROPERTIES
                     ENVIRONMENT "${CFDDEM_TEST_ENV}" TIMEOUT 120)

# ---- lmp_cfddem end to end in small cases (tests/lammps/lmp_cases.py, one entry each) ------
# -h lists our styles; -restart2data of a bonded sample; the DEM-only bonded shear scene
# reduced breaks bonds; the demo runs to its peak (and, cut short, reports none).
foreach(_case Help Restart2data BondedShear Demo)
  string(TOLOWER ${_case} _name)
  add_test(NAME lammps_lmp_${_name}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/lmp_cases.py ${_lmp} ${_case})
  set_tests_properties(lammps_lmp_${_name} PROPERTIES ENVIRONMENT "${CFDDEM_TEST_ENV}" TIMEOUT 300)
endforeach()
