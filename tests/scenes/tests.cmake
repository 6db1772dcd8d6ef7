# Scene tests (included by tests/CMakeLists.txt).
# scenes_analysis: the post-processing formulas and log parsing on synthetic logs with
# hand-computed answers (Python, no LAMMPS needed).
add_test(NAME scenes_analysis
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/test_analysis.py)
set_tests_properties(scenes_analysis PROPERTIES TIMEOUT 120)

# The reduced scenes end to end with lmp_cfddem (finite, bounded state; analysis reads them).
if(TARGET lmp_cfddem)
  foreach(scene injection permeability)
    add_test(NAME scenes_${scene}
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/test_scenes.py
                     $<TARGET_FILE:lmp_cfddem> ${scene})
    set_tests_properties(scenes_${scene} PROPERTIES TIMEOUT 300
                         ENVIRONMENT "${CFDDEM_TEST_ENV}")
  endforeach()
endif()
