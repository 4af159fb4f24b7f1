# tests/export: the graphics exports and the result reader, checked with independent readers.
#   export.samples            write_sample_gltf writes sample robots (7 revolute joints; a mix
#                             with a prismatic joint and a zero offset), each with a motion, as
#                             .gltf, .glb and .wrl; the fixture of the cases below
#   export.npm_ci             installs gltf-validator (pinned in package-lock.json) into this
#                             build folder; the fixture of export.gltf_validator
#   export.gltf_validator     the Khronos glTF validator over the .gltf and .glb files: no error,
#                             warning or info
#   export.gltf_selftest      the validator reports broken copies of a sample
#   export.vrml_syntax        check_vrml.py: VRML97 tokens, pairs, node and field names, DEF and
#                             ROUTE names and event types, interpolator keys
#   export.vrml_selftest      check_vrml.py fails on broken copies
#   export.vrml_castle        tovrmlx3d (Debian view3dscene; left out if it is not installed)
#                             parses the .wrl files without a warning
#   export.result_reader      `lbrm run` writes a .mat and a .csv, read_result_file reads both
# node and npm are required as for tests/editors; -DLBRM_EXPORT_TESTS=OFF leaves the node cases
# out on purpose.
option(LBRM_EXPORT_TESTS "check the glTF export with the Khronos validator (node)" ON)
find_program(LBRM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)

add_executable(write_sample_gltf write_sample_gltf.cpp)
target_link_libraries(write_sample_gltf PRIVATE lbrm_robot)
add_executable(read_result_file read_result_file.cpp)
target_link_libraries(read_result_file PRIVATE lbrm_results)

set(samples ${CMAKE_CURRENT_BINARY_DIR}/samples)
add_test(NAME export.samples COMMAND write_sample_gltf ${samples})
# and what `lbrm export` writes of a real model along a real run (lbr3.gltf, .glb, .wrl)
add_test(NAME export.model
         COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/export_model.py $<TARGET_FILE:lbrm>
                 ${samples})
set_tests_properties(export.samples export.model PROPERTIES FIXTURES_SETUP export_samples
                     LABELS export TIMEOUT 300)

add_test(NAME export.vrml_syntax
         COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_vrml.py ${samples}/iiwa.wrl
                 ${samples}/mixed.wrl ${samples}/lbr3.wrl)
add_test(NAME export.vrml_selftest
         COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_vrml.py --selftest
                 ${samples}/iiwa.wrl)
set_tests_properties(export.vrml_syntax export.vrml_selftest PROPERTIES
                     FIXTURES_REQUIRED export_samples LABELS export TIMEOUT 60)

find_program(LBRM_TOVRMLX3D tovrmlx3d)
if(LBRM_TOVRMLX3D)
    add_test(NAME export.vrml_castle
             COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_vrml.py --tovrmlx3d
                     ${LBRM_TOVRMLX3D} ${samples}/iiwa.wrl ${samples}/mixed.wrl
                     ${samples}/lbr3.wrl)
    set_tests_properties(export.vrml_castle PROPERTIES FIXTURES_REQUIRED export_samples
                         LABELS export TIMEOUT 120)
else()
    message(STATUS "lbrm: tovrmlx3d not found (Debian view3dscene), export.vrml_castle left out")
endif()

add_test(NAME export.result_reader
         COMMAND ${LBRM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_and_read.py $<TARGET_FILE:lbrm>
                 $<TARGET_FILE:read_result_file>)
set_tests_properties(export.result_reader PROPERTIES LABELS export TIMEOUT 300)

if(NOT LBRM_EXPORT_TESTS)
    message(STATUS "lbrm: export.gltf_validator left out (LBRM_EXPORT_TESTS=OFF)")
    return()
endif()
find_program(LBRM_NODE NAMES node nodejs)
find_program(LBRM_NPM npm)
if(NOT LBRM_NODE OR NOT LBRM_NPM)
    message(FATAL_ERROR "tests/export needs node (>= 18) and npm for the Khronos glTF validator "
                        "(Debian 12: apt-get install nodejs npm), or configure with "
                        "-DLBRM_EXPORT_TESTS=OFF to leave it out; node: ${LBRM_NODE}, "
                        "npm: ${LBRM_NPM}")
endif()
set(npm_dir ${CMAKE_CURRENT_BINARY_DIR}/npm)
configure_file(package.json ${npm_dir}/package.json COPYONLY)
configure_file(package-lock.json ${npm_dir}/package-lock.json COPYONLY)
add_test(NAME export.npm_ci
         COMMAND ${LBRM_NPM} ci --no-audit --no-fund --prefer-offline
         WORKING_DIRECTORY ${npm_dir})
set_tests_properties(export.npm_ci PROPERTIES FIXTURES_SETUP export_npm LABELS export
                     TIMEOUT 300 ENVIRONMENT "npm_config_update_notifier=false")
add_test(NAME export.gltf_validator
         COMMAND ${LBRM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/validate_gltf.js ${samples}/iiwa.gltf
                 ${samples}/iiwa.glb ${samples}/mixed.gltf ${samples}/mixed.glb
                 ${samples}/lbr3.gltf ${samples}/lbr3.glb)
add_test(NAME export.gltf_selftest
         COMMAND ${LBRM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/validate_gltf.js --selftest
                 ${samples}/mixed.gltf)
set_tests_properties(export.gltf_validator export.gltf_selftest PROPERTIES
                     FIXTURES_REQUIRED "export_npm;export_samples" LABELS export TIMEOUT 120
                     ENVIRONMENT "NODE_PATH=${npm_dir}/node_modules")
