# Tests of the benchmark tools (included by tests/CMakeLists.txt).
# tools_bench_scaling: bench_scaling.py's table from hand-made measurements and its option
# checks; with lmp_cfddem also a two-scale scan on one rank.
if(TARGET lmp_cfddem)
  add_test(NAME tools_bench_scaling
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/test_bench_scaling.py
                   $<TARGET_FILE:lmp_cfddem>)
  set_tests_properties(tools_bench_scaling PROPERTIES TIMEOUT 300 ENVIRONMENT "${CFDDEM_TEST_ENV}")
else()
  add_test(NAME tools_bench_scaling
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/test_bench_scaling.py)
  set_tests_properties(tools_bench_scaling PROPERTIES TIMEOUT 60)
endif()
# tools_bench_scaling_measure: the repeat bench_scaling.py keeps (least CPU time) and what it
# reports of it, on canned measurements (no LAMMPS).
add_test(NAME tools_bench_scaling_measure
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/test_bench_scaling_measure.py)
set_tests_properties(tools_bench_scaling_measure PROPERTIES TIMEOUT 60)
