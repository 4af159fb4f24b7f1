# Each folder registers its own ctest cases.
foreach(dir unit lang sim conformance fuzz robot bench editors repl export)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
        add_subdirectory(${dir})
    endif()
endforeach()
