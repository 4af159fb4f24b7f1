# tests/repl: `lbrm repl` as its users drive it.
#   repl.script_tour     a script through standard input (`lbrm repl < tour.script`): load,
#                        documentation, parameters, set, simulate, print, values, plot, save
#   repl.script_errors   a script with errors: each reported, the script goes on, exit code 65
#   repl.interactive     at a terminal (tmux): Tab completion, Ctrl-C at the prompt and during a
#                        simulation (the rows are kept), history kept between sessions, Ctrl-D
# The session's commands one by one are unit tests (tests/unit/cli/test_repl_session.cpp).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_program(LBRM_TMUX tmux)
if(NOT LBRM_TMUX)
    message(FATAL_ERROR "tests/repl needs tmux to drive the REPL at a terminal "
                        "(Debian 12: apt-get install tmux)")
endif()
set(here ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME repl.script_tour
         COMMAND ${Python3_EXECUTABLE} ${here}/script_test.py $<TARGET_FILE:lbrm>
                 ${here}/tour.script ${here}/tour.expected 0 tour_res.csv)
add_test(NAME repl.script_errors
         COMMAND ${Python3_EXECUTABLE} ${here}/script_test.py $<TARGET_FILE:lbrm>
                 ${here}/errors.script ${here}/errors.expected 65)
add_test(NAME repl.interactive
         COMMAND ${Python3_EXECUTABLE} ${here}/interactive_test.py $<TARGET_FILE:lbrm>)
# the interactive test types with pauses: give it room, and keep it off the other tmux users
set_tests_properties(repl.interactive PROPERTIES TIMEOUT 180 RUN_SERIAL TRUE)
