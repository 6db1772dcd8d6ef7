# Scene tests (included by tests/CMakeLists.txt).
# scenes_analysis: the post-processing formulas and log parsing on synthetic logs with
# hand-computed answers (Python, no LAMMPS needed).
add_test(NAME scenes_analysis
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/test_analysis.py)
set_tests_properties(scenes_analysis PROPERTIES TIMEOUT 120)
