# The Modelica compliance suite through lbrm's front end, with a ratchet: the test fails when the
# pass count falls below tests/conformance/baseline.txt. Skipped when the suite is not present.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(LBRM_COMPLIANCE_DIR ${PROJECT_SOURCE_DIR}/../shared/conformance/modelica-compliance
    CACHE PATH "folder holding ModelicaCompliance/")
if(EXISTS ${LBRM_COMPLIANCE_DIR}/ModelicaCompliance)
    add_test(NAME conformance.compliance
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_compliance.py
                     ${LBRM_COMPLIANCE_DIR} --lbrm $<TARGET_FILE:lbrm> --jobs 2 --quiet
                     --baseline ${CMAKE_CURRENT_SOURCE_DIR}/baseline.txt)
    set_tests_properties(conformance.compliance PROPERTIES LABELS conformance TIMEOUT 900)
else()
    message(STATUS "compliance suite not found at ${LBRM_COMPLIANCE_DIR}: "
                   "conformance.compliance skipped")
endif()
