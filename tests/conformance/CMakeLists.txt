# The Modelica compliance suite through lbrm's front end, with a ratchet: the test fails when the
# pass count falls below tests/conformance/baseline.txt. Skipped when the suite is not present.
# The system interpreter first: a version-manager shim (pyenv) costs about a second per start,
# which is most of a case's time. The runners need only the standard library.
find_program(LBRM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT LBRM_PYTHON)
    find_package(Python3 REQUIRED COMPONENTS Interpreter)
    set(LBRM_PYTHON ${Python3_EXECUTABLE} CACHE FILEPATH "python3 for the test runners" FORCE)
endif()
set(LBRM_COMPLIANCE_DIR ${PROJECT_SOURCE_DIR}/../shared/conformance/modelica-compliance
    CACHE PATH "folder holding ModelicaCompliance/")
if(EXISTS ${LBRM_COMPLIANCE_DIR}/ModelicaCompliance)
    add_test(NAME conformance.compliance
             COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_compliance.py
                     ${LBRM_COMPLIANCE_DIR} --lbrm $<TARGET_FILE:lbrm> --jobs 2 --quiet
                     --baseline ${CMAKE_CURRENT_SOURCE_DIR}/baseline.txt)
    set_tests_properties(conformance.compliance PROPERTIES LABELS conformance TIMEOUT 900)
else()
    message(STATUS "compliance suite not found at ${LBRM_COMPLIANCE_DIR}: "
                   "conformance.compliance skipped")
endif()
