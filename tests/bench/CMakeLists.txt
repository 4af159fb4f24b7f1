# Benchmarks are run by hand (tests/bench/README.md); ctest only checks that the generators work
# at small sizes, with no timing goal.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME bench.frontend_scaling_smoke
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/frontend_scaling.py
                 --lbrm $<TARGET_FILE:lbrm> --smoke)
set_tests_properties(bench.frontend_scaling_smoke PROPERTIES LABELS bench TIMEOUT 120)
add_test(NAME bench.reduce_scaling_smoke
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/reduce_scaling.py
                 --lbrm $<TARGET_FILE:lbrm> --smoke)
set_tests_properties(bench.reduce_scaling_smoke PROPERTIES LABELS bench TIMEOUT 300)
