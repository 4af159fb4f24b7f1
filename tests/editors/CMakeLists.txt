# tests/editors: the editor support in editors/, checked with the editors' own engines.
#   editors.npm_ci            installs vscode-textmate and vscode-oniguruma (pinned in
#                             package-lock.json) into this build folder, so the source tree
#                             stays clean; the fixture of the vscode cases
#   editors.vscode_grammar    the TextMate grammar tokenizes every .lbr under stdlib/, examples/
#                             and tests/ with known scopes only, closed strings and comments and
#                             paired brackets; known lines give the expected scopes
#   editors.vscode_manifest   package.json, language-configuration.json (folding markers pair
#                             up over the corpus), snippets
#   editors.vscode_selftest   each of those checks fails on an input made to fail it
#   editors.vim_syntax        vim, headless, over sample.lbr: filetype, syntax groups, folds;
#                             over stdlib/ and examples/: no string or comment left open
#   editors.vim_selftest      those checks fail on broken copies of editors/vim
# node, npm and vim are required (CI installs them): a missing one fails the configuration
# rather than skipping the cases; -DLBRM_EDITOR_TESTS=OFF leaves the cases out on purpose.
option(LBRM_EDITOR_TESTS "check editors/ with node (VS Code's grammar engine) and vim" ON)
if(NOT LBRM_EDITOR_TESTS)
    message(STATUS "lbrm: tests/editors left out (LBRM_EDITOR_TESTS=OFF)")
    return()
endif()
set(off_hint "or configure with -DLBRM_EDITOR_TESTS=OFF to leave these tests out")
find_program(LBRM_NODE NAMES node nodejs)
find_program(LBRM_NPM npm)
find_program(LBRM_VIM vim)
if(NOT LBRM_NODE OR NOT LBRM_NPM)
    message(FATAL_ERROR "tests/editors needs node (>= 18) and npm to check editors/vscode "
                        "(Debian 12: apt-get install nodejs npm), ${off_hint}; node: ${LBRM_NODE}, "
                        "npm: ${LBRM_NPM}")
endif()
if(NOT LBRM_VIM)
    message(FATAL_ERROR "tests/editors needs vim with +syntax to check editors/vim (Debian 12: "
                        "apt-get install vim; vim-tiny has no syntax highlighting), ${off_hint}")
endif()
execute_process(COMMAND ${LBRM_VIM} --version OUTPUT_VARIABLE vim_version RESULT_VARIABLE vim_rc)
if(NOT vim_rc EQUAL 0 OR NOT vim_version MATCHES "\\+syntax")
    message(FATAL_ERROR "${LBRM_VIM} has no +syntax (vim-tiny?); tests/editors needs the vim "
                        "package (Debian 12: apt-get install vim), ${off_hint}")
endif()

set(npm_dir ${CMAKE_CURRENT_BINARY_DIR}/npm)
configure_file(package.json ${npm_dir}/package.json COPYONLY)
configure_file(package-lock.json ${npm_dir}/package-lock.json COPYONLY)

add_test(NAME editors.npm_ci
         COMMAND ${LBRM_NPM} ci --no-audit --no-fund --prefer-offline
         WORKING_DIRECTORY ${npm_dir})
set_tests_properties(editors.npm_ci PROPERTIES FIXTURES_SETUP editors_npm LABELS editors
                     TIMEOUT 300 ENVIRONMENT "npm_config_update_notifier=false")

foreach(mode grammar manifest selftest)
    set(name editors.vscode_${mode})
    if(mode STREQUAL "grammar")
        set(mode corpus)
    endif()
    add_test(NAME ${name}
             COMMAND ${LBRM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/vscode_grammar.js
                     --root ${PROJECT_SOURCE_DIR} ${mode})
    set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED editors_npm LABELS editors
                         TIMEOUT 120 ENVIRONMENT "NODE_PATH=${npm_dir}/node_modules")
endforeach()

add_test(NAME editors.vim_syntax
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/vim_syntax.sh ${LBRM_VIM} ${PROJECT_SOURCE_DIR})
add_test(NAME editors.vim_selftest
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/vim_syntax.sh ${LBRM_VIM} ${PROJECT_SOURCE_DIR}
                 --selftest)
set_tests_properties(editors.vim_syntax editors.vim_selftest PROPERTIES LABELS editors TIMEOUT 60)
