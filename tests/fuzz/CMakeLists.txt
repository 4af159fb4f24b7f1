# libFuzzer targets: built only with -DLBRM_FUZZ=ON and clang (tests/fuzz/run.sh does both).
# The parser's sources are compiled into the target with the fuzzer's instrumentation, so the
# rest of the build folder is unaffected.
if(NOT LBRM_FUZZ)
    return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(WARNING "LBRM_FUZZ needs clang (libFuzzer); the fuzz targets are not built")
    return()
endif()

file(GLOB LBRM_FUZZ_SYNTAX_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lang/syntax/*.cpp)
list(FILTER LBRM_FUZZ_SYNTAX_SOURCES EXCLUDE REGEX ".*/empty_module\\.cpp$")
add_executable(fuzz_parser fuzz_parser.cpp ${LBRM_FUZZ_SYNTAX_SOURCES})
target_include_directories(fuzz_parser PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fuzz_parser PRIVATE taocpp::pegtl fmt::fmt)
target_compile_options(fuzz_parser PRIVATE -fsanitize=fuzzer,address,undefined
                       -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
target_link_options(fuzz_parser PRIVATE -fsanitize=fuzzer,address,undefined)

# The whole front end (parse, library, flatten), instrumented the same way.
set(LBRM_FUZZ_FRONTEND_SOURCES)
foreach(dir syntax library expr sema flatten)
    file(GLOB found CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/lang/${dir}/*.cpp)
    list(APPEND LBRM_FUZZ_FRONTEND_SOURCES ${found})
endforeach()
list(FILTER LBRM_FUZZ_FRONTEND_SOURCES EXCLUDE REGEX ".*/empty_module\\.cpp$")
add_executable(fuzz_frontend fuzz_frontend.cpp ${LBRM_FUZZ_FRONTEND_SOURCES})
target_include_directories(fuzz_frontend PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fuzz_frontend PRIVATE taocpp::pegtl fmt::fmt)
target_compile_options(fuzz_frontend PRIVATE -fsanitize=fuzzer,address,undefined
                       -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
target_link_options(fuzz_frontend PRIVATE -fsanitize=fuzzer,address,undefined)
