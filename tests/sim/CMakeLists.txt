# Simulation cases: one ctest case per tests/sim/*.lbr (`sim.<case>`), run by run_sim.py, which
# reads the result with scipy and checks the expectations in the case's comments.
find_program(LBRM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
file(GLOB sim_cases CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/*.lbr)
foreach(case ${sim_cases})
    get_filename_component(name ${case} NAME_WE)
    add_test(NAME sim.${name}
             COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_sim.py --lbrm $<TARGET_FILE:lbrm>
                     ${CMAKE_CURRENT_SOURCE_DIR}/${case})
    set_tests_properties(sim.${name} PROPERTIES LABELS sim TIMEOUT 300)
endforeach()

# the main example (the README's first command runs it) to its end, with its own checks
add_test(NAME sim.main_example
         COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_sim.py --lbrm $<TARGET_FILE:lbrm>
                 ${PROJECT_SOURCE_DIR}/examples/two_axis_drive.lbr)
set_tests_properties(sim.main_example PROPERTIES LABELS sim TIMEOUT 300)

# the online IK example (a 6D pose command through Lbrm.IK.Lagrange at 1 kHz), its first 50 ms
add_test(NAME sim.online_ik
         COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_sim.py --lbrm $<TARGET_FILE:lbrm>
                 ${PROJECT_SOURCE_DIR}/examples/online/Lbr3OnlineIK.lbr)
set_tests_properties(sim.online_ik PROPERTIES LABELS sim TIMEOUT 300)

# Ctrl-C keeps the rows computed (needs a POSIX signal; the run is killed after about a second)
add_test(NAME sim.interrupt
         COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_interrupt.py --lbrm $<TARGET_FILE:lbrm>)
set_tests_properties(sim.interrupt PROPERTIES LABELS sim TIMEOUT 120)
