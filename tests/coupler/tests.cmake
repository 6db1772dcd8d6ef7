# ctest entries of the coupler that run under mpirun: the distributed grid and its pressure
# solvers (tests/coupler/mpi), one entry per process count, oversubscribed where the machine
# has fewer cores.
set(_target coupler_test_distributed_grid)
add_executable(${_target} ${CMAKE_CURRENT_LIST_DIR}/mpi/test_distributed_grid.cpp)
target_link_libraries(${_target} PRIVATE GTest::gtest cfddem::coupler_research MPI::MPI_CXX)
set_target_properties(${_target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
foreach(_np 1 2 3 4)
  add_test(NAME coupler_distributed_grid_np${_np}
           COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np ${_np} $<TARGET_FILE:${_target}>)
  set_tests_properties(coupler_distributed_grid_np${_np} PROPERTIES ENVIRONMENT "${CFDDEM_TEST_ENV}" TIMEOUT 300)
endforeach()

# The Coupler's step on the divided grid against the replicated one (tests/coupler/mpi).
set(_target coupler_test_distributed_coupler)
add_executable(${_target} ${CMAKE_CURRENT_LIST_DIR}/mpi/test_distributed_coupler.cpp)
target_link_libraries(${_target} PRIVATE GTest::gtest cfddem::coupler MPI::MPI_CXX)
target_compile_definitions(${_target} PRIVATE CFDDEM_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/tests")
set_target_properties(${_target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
foreach(_np 1 2 3 4)
  add_test(NAME coupler_distributed_coupler_np${_np}
           COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np ${_np} $<TARGET_FILE:${_target}>)
  set_tests_properties(coupler_distributed_coupler_np${_np} PROPERTIES ENVIRONMENT "${CFDDEM_TEST_ENV}" TIMEOUT 300)
endforeach()
