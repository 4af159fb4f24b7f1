# tests/lang: one ctest case per .lbr file (`lang.<folder>.<case>`), run by run_case.py against
# the expectations in the file's comments. Files under a folder or with a name starting with `_`
# are support files (libraries read through --lib), not cases.
# The system interpreter first: a version-manager shim (pyenv) costs about a second per start,
# which is most of a case's time. The runners need only the standard library.
find_program(LBRM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT LBRM_PYTHON)
    find_package(Python3 REQUIRED COMPONENTS Interpreter)
    set(LBRM_PYTHON ${Python3_EXECUTABLE} CACHE FILEPATH "python3 for the test runners" FORCE)
endif()

# Known failures: cases whose expectation is right and lbrm is not yet (one `folder/case.lbr  why`
# a line). They run with WILL_FAIL, so a case that starts passing fails until it leaves the list.
set(known_failures)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/known_failures.txt)
    file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/known_failures.txt lines)
    foreach(line ${lines})
        if(line MATCHES "^([^# \t][^ \t]*\\.lbr)")
            list(APPEND known_failures ${CMAKE_MATCH_1})
        endif()
    endforeach()
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/known_failures.txt)

file(GLOB_RECURSE lang_cases CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/*.lbr)
foreach(case ${lang_cases})
    if(case MATCHES "(^|/)_")
        continue()
    endif()
    string(REGEX REPLACE "\\.lbr$" "" name ${case})
    string(REPLACE "/" "." name ${name})
    add_test(NAME lang.${name}
             COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_case.py
                     --lbrm $<TARGET_FILE:lbrm> ${CMAKE_CURRENT_SOURCE_DIR}/${case}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(lang.${name} PROPERTIES LABELS lang TIMEOUT 120)
    if(case IN_LIST known_failures)
        set_tests_properties(lang.${name} PROPERTIES WILL_FAIL TRUE LABELS "lang;known-failure")
    endif()
endforeach()

# Every registered diagnostic code has a case, and every code a case expects is registered.
add_test(NAME lang.registry
         COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_registry.py
                 --def ${PROJECT_SOURCE_DIR}/lang/syntax/diagnostic_codes.def
                 --cases ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(lang.registry PROPERTIES LABELS lang)
