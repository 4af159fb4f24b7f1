# Unit tests: one doctest executable per module folder (tests/unit/<module>/*.cpp links
# lbrm_<module>), each test case registered with ctest as `unit.<module>.<case>`.
include(/usr/lib/cmake/doctest/doctest.cmake OPTIONAL RESULT_VARIABLE have_doctest_cmake)
find_package(doctest REQUIRED)

file(GLOB modules RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(module ${modules})
    if(NOT IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${module})
        continue()
    endif()
    file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
    if(NOT srcs)
        continue()
    endif()
    add_executable(unit_${module} ${CMAKE_CURRENT_SOURCE_DIR}/doctest_main.cpp ${srcs})
    target_link_libraries(unit_${module} PRIVATE lbrm_${module} doctest::doctest)
    target_compile_definitions(unit_${module} PRIVATE
        LBRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        LBRM_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
    doctest_discover_tests(unit_${module} TEST_PREFIX "unit.${module}.")
endforeach()

# unit_symbolic flattens small models to get the flat functions it differentiates
if(TARGET unit_symbolic)
    target_link_libraries(unit_symbolic PRIVATE lbrm_flatten)
endif()
