cmake_minimum_required(VERSION 3.25)
project(lbrm VERSION 0.1.0 DESCRIPTION "modeling and simulation of redundant light-weight robots"
        LANGUAGES C CXX)  # C: LLVM's CMake package checks with the C compiler

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(LBRM_WERROR "treat warnings as errors" OFF)
option(LBRM_SANITIZE "build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LBRM_FUZZ "build the libFuzzer targets (needs clang)" OFF)
option(LBRM_TESTS "build the tests" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wshadow=local)  # clang 14 has no `local` flavour
endif()
if(LBRM_WERROR)
    add_compile_options(-Werror)
endif()
if(LBRM_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                        -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_PREFIX_PATH /usr/share/pegtl/cmake)
find_package(pegtl 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED CONFIG)
# The native back end of the runtime (runtime/eval/jit*.cpp) is built when LLVM 14 is found
# (Debian llvm-14-dev); without it, compiled models run on the VM.
option(LBRM_JIT "build the LLVM native back end if LLVM 14 is found" ON)
if(LBRM_JIT)
    find_package(LLVM 14 CONFIG QUIET PATHS /usr/lib/llvm-14/lib/cmake/llvm NO_DEFAULT_PATH)
endif()

# The stdlib is embedded in the binary: every stdlib/*.lbr becomes a string in a generated file.
file(GLOB_RECURSE LBRM_STDLIB_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/stdlib/*.lbr
     ${PROJECT_SOURCE_DIR}/stdlib/package.order ${PROJECT_SOURCE_DIR}/stdlib/*/package.order)
set(LBRM_STDLIB_CPP ${PROJECT_BINARY_DIR}/generated/embedded_stdlib.cpp)
add_custom_command(
    OUTPUT ${LBRM_STDLIB_CPP}
    COMMAND ${CMAKE_COMMAND} -DSTDLIB_DIR=${PROJECT_SOURCE_DIR}/stdlib -DOUTPUT=${LBRM_STDLIB_CPP}
            -P ${PROJECT_SOURCE_DIR}/runtime/cli/embed_stdlib.cmake
    DEPENDS ${LBRM_STDLIB_FILES} ${PROJECT_SOURCE_DIR}/runtime/cli/embed_stdlib.cmake
    COMMENT "embedding stdlib")

# One static library per front-end module, layered: syntax <- library, expr <- flatten.
# Sources are globbed so a module's owner can add files without touching this file.
function(lbrm_module name)
    cmake_parse_arguments(M "" "" "DIRS;DEPS;EXCLUDE" ${ARGN})
    set(srcs)
    foreach(dir ${M_DIRS})
        file(GLOB_RECURSE found CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${dir}/*.cpp)
        list(APPEND srcs ${found})
    endforeach()
    foreach(pattern ${M_EXCLUDE})
        list(FILTER srcs EXCLUDE REGEX ${pattern})
    endforeach()
    if(NOT srcs)  # a module whose files are not written yet
        set(srcs ${PROJECT_SOURCE_DIR}/lang/syntax/empty_module.cpp)
    endif()
    add_library(${name} STATIC ${srcs})
    target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(${name} PUBLIC ${M_DEPS})
endfunction()

lbrm_module(lbrm_syntax DIRS lang/syntax DEPS taocpp::pegtl fmt::fmt)
lbrm_module(lbrm_library DIRS lang/library DEPS lbrm_syntax)
lbrm_module(lbrm_expr DIRS lang/expr DEPS lbrm_syntax)
lbrm_module(lbrm_flatten DIRS lang/sema lang/flatten DEPS lbrm_library lbrm_expr)
# Symbolic reduction, layered: symbolic (expression DAG) and graph (pure graph algorithms) <- dae.
lbrm_module(lbrm_symbolic DIRS lang/symbolic DEPS lbrm_expr)
lbrm_module(lbrm_graph DIRS lang/graph)
lbrm_module(lbrm_dae DIRS lang/dae DEPS lbrm_symbolic lbrm_graph lbrm_flatten Eigen3::Eigen)
add_library(lbrm_lang INTERFACE)
target_link_libraries(lbrm_lang INTERFACE lbrm_dae lbrm_flatten Eigen3::Eigen)

# The runtime: eval (programs, VM, native back end) <- solve (IDA); results (files) is separate.
if(LLVM_FOUND)
    lbrm_module(lbrm_eval DIRS runtime/eval DEPS lbrm_dae)
    target_include_directories(lbrm_eval SYSTEM PRIVATE ${LLVM_INCLUDE_DIRS})
    target_compile_definitions(lbrm_eval PUBLIC LBRM_HAVE_JIT=1)
    target_link_libraries(lbrm_eval PRIVATE LLVM)  # the one shared libLLVM-14.so
    message(STATUS "lbrm: native back end with LLVM ${LLVM_PACKAGE_VERSION}")
else()
    lbrm_module(lbrm_eval DIRS runtime/eval DEPS lbrm_dae EXCLUDE "/jit[^/]*\\.cpp$")
    message(STATUS "lbrm: LLVM 14 not found, compiled models run on the VM only")
endif()
lbrm_module(lbrm_results DIRS runtime/results)
lbrm_module(lbrm_solve DIRS runtime/solve DEPS lbrm_eval SUNDIALS::ida_shared
            SUNDIALS::nvecserial_shared SUNDIALS::sunmatrixdense_shared
            SUNDIALS::sunlinsoldense_shared SUNDIALS::sunmatrixsparse_shared
            SUNDIALS::sunlinsolklu_shared)

# Robots as description tables: extracted from models, imported from URDF, exported (IK table,
# URDF, VRML97, glTF), with their forward kinematics.
lbrm_module(lbrm_robot DIRS runtime/robot DEPS lbrm_flatten Eigen3::Eigen fmt::fmt)
# URDF import/export: liburdfdom (Debian: liburdfdom-dev), privately; its parser's log output
# (console_bridge) is captured by runtime/robot/urdf_import.cpp.
find_package(urdfdom REQUIRED)
target_link_libraries(lbrm_robot PRIVATE urdfdom::urdfdom_model)
# Inverse kinematics with the stdlib's IK models (stdlib/Lbrm/IK), compiled once per robot.
lbrm_module(lbrm_ik DIRS runtime/ik DEPS lbrm_solve lbrm_robot lbrm_lang)

file(GLOB_RECURSE LBRM_CLI_SOURCES CONFIGURE_DEPENDS runtime/cli/*.cpp)
list(FILTER LBRM_CLI_SOURCES EXCLUDE REGEX ".*/cli/main\\.cpp$")
add_library(lbrm_cli STATIC ${LBRM_CLI_SOURCES} ${LBRM_STDLIB_CPP})
target_link_libraries(lbrm_cli PUBLIC lbrm_lang lbrm_solve lbrm_results lbrm_robot lbrm_ik)
# the REPL's line editing: libedit (BSD licensed; GNU readline would make the binary GPL)
find_path(LIBEDIT_INCLUDE_DIR histedit.h REQUIRED)
find_library(LIBEDIT_LIBRARY edit REQUIRED)
target_include_directories(lbrm_cli PRIVATE ${LIBEDIT_INCLUDE_DIR})
target_link_libraries(lbrm_cli PRIVATE ${LIBEDIT_LIBRARY})
target_compile_definitions(lbrm_cli PRIVATE LBRM_VERSION="${PROJECT_VERSION}")

add_executable(lbrm runtime/cli/main.cpp)
target_link_libraries(lbrm PRIVATE lbrm_cli)

if(LBRM_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
