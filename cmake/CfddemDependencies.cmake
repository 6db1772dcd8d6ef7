# Imported targets for every dependency (Debian 12 packages).
#   Eigen3::Eigen, FFTW3::fftw3, FFTW3::fftw3f, FFTW3::fftw3_mpi, MPI::MPI_CXX, GTest::gtest, LAMMPS::lammps, cfddem::lammps_internal
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(MPI REQUIRED COMPONENTS C CXX)

find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
if(NOT TARGET FFTW3::fftw3)
  add_library(FFTW3::fftw3 INTERFACE IMPORTED)
  target_link_libraries(FFTW3::fftw3 INTERFACE PkgConfig::FFTW3)
endif()
# Single precision (fftwf_*, the float fast-Poisson preconditioner): same Debian package.
pkg_check_modules(FFTW3F REQUIRED IMPORTED_TARGET fftw3f)
if(NOT TARGET FFTW3::fftw3f)
  add_library(FFTW3::fftw3f INTERFACE IMPORTED)
  target_link_libraries(FFTW3::fftw3f INTERFACE PkgConfig::FFTW3F)
endif()

# FFTW's MPI transforms (the fast-Poisson preconditioner on a distributed grid), Debian
# libfftw3-mpi-dev, which ships no pkg-config file.
find_path(FFTW3_MPI_INCLUDE_DIR fftw3-mpi.h HINTS ${FFTW3_INCLUDE_DIRS})
find_library(FFTW3_MPI_LIBRARY fftw3_mpi HINTS ${FFTW3_LIBRARY_DIRS})
if(NOT FFTW3_MPI_INCLUDE_DIR OR NOT FFTW3_MPI_LIBRARY)
  message(FATAL_ERROR "FFTW's MPI library (fftw3-mpi.h, libfftw3_mpi) not found: install libfftw3-mpi-dev")
endif()
if(NOT TARGET FFTW3::fftw3_mpi)
  add_library(FFTW3::fftw3_mpi UNKNOWN IMPORTED)
  set_target_properties(FFTW3::fftw3_mpi PROPERTIES IMPORTED_LOCATION ${FFTW3_MPI_LIBRARY}
                        INTERFACE_INCLUDE_DIRECTORIES ${FFTW3_MPI_INCLUDE_DIR})
  target_link_libraries(FFTW3::fftw3_mpi INTERFACE FFTW3::fftw3 MPI::MPI_C)
endif()

if(CFDDEM_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()

if(CFDDEM_BUILD_LAMMPS_PACKAGE)
  find_package(LAMMPS REQUIRED CONFIG)
  # Styles need LAMMPS headers that liblammps-dev does not ship (neigh_request.h,
  # fix_neigh_history.h, math_const.h, lammpsplugin.h, ...). They come from the Debian
  # source package of the same version; tools/fetch_lammps_source.sh caches it.
  if(NOT CFDDEM_LAMMPS_SOURCE_DIR)
    set(_cache ${CMAKE_BINARY_DIR}/_deps/lammps-src)
    if(NOT EXISTS ${_cache}/src/fix_neigh_history.h)
      message(STATUS "cfddem: fetching the LAMMPS source headers into ${_cache}")
      execute_process(COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/../tools/fetch_lammps_source.sh ${_cache}
                      RESULT_VARIABLE _rc)
      if(NOT _rc EQUAL 0)
        message(FATAL_ERROR "cfddem: could not get the LAMMPS source package; set "
                            "CFDDEM_LAMMPS_SOURCE_DIR to a LAMMPS src/ folder of version "
                            "29 Sep 2021 (update 2)")
      endif()
    endif()
    set(CFDDEM_LAMMPS_SOURCE_DIR ${_cache}/src CACHE PATH "" FORCE)
  endif()
  if(NOT EXISTS ${CFDDEM_LAMMPS_SOURCE_DIR}/fix_neigh_history.h)
    message(FATAL_ERROR "cfddem: CFDDEM_LAMMPS_SOURCE_DIR=${CFDDEM_LAMMPS_SOURCE_DIR} "
                        "has no fix_neigh_history.h (expected a LAMMPS src/ folder)")
  endif()
  # The installed headers must be the same version as the source ones.
  if(EXISTS /usr/include/lammps/pair.h)
    file(READ ${CFDDEM_LAMMPS_SOURCE_DIR}/pair.h _src_pair)
    file(READ /usr/include/lammps/pair.h _inst_pair)
    if(NOT _src_pair STREQUAL _inst_pair)
      message(FATAL_ERROR "cfddem: ${CFDDEM_LAMMPS_SOURCE_DIR} does not match the installed "
                          "LAMMPS headers (different version)")
    endif()
  endif()
  add_library(cfddem_lammps_internal INTERFACE)
  add_library(cfddem::lammps_internal ALIAS cfddem_lammps_internal)
  # Installed headers first, then the source tree (GRANULAR for pair_granular.h).
  target_include_directories(cfddem_lammps_internal SYSTEM INTERFACE
      ${CFDDEM_LAMMPS_SOURCE_DIR} ${CFDDEM_LAMMPS_SOURCE_DIR}/GRANULAR)
  target_link_libraries(cfddem_lammps_internal INTERFACE LAMMPS::lammps MPI::MPI_CXX)
endif()
