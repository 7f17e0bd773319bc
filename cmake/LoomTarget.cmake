# loom_library(NAME EXPORT_NAME NAME SOURCES ... PUBLIC_DEPS ... PRIVATE_DEPS ...)
# One static library per subsystem folder: public headers in include/, private code in src/
# (docs/architecture.md). It is also reachable as Loom::<EXPORT_NAME>, the name a game uses
# after find_package(Loom), and is installed with its headers under include/loom.
function(loom_library name)
    cmake_parse_arguments(ARG "" "EXPORT_NAME" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
    add_library(${name} STATIC ${ARG_SOURCES})
    add_library(Loom::${ARG_EXPORT_NAME} ALIAS ${name})
    set_target_properties(${name} PROPERTIES EXPORT_NAME ${ARG_EXPORT_NAME})
    target_include_directories(${name}
        PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
               $<INSTALL_INTERFACE:include/loom>
        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
    target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
    loom_warnings(${name})
    install(TARGETS ${name} EXPORT LoomTargets ARCHIVE DESTINATION lib)
    install(DIRECTORY include/ DESTINATION include/loom)
endfunction()

function(loom_warnings target)
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                                             -Wno-missing-field-initializers)
endfunction()

# loom_test(NAME SOURCES ... DEPS ... [FIXTURE F]): one gtest executable; each TEST is its own
# ctest (needing the ctest fixture F first, when given).
function(loom_test name)
    cmake_parse_arguments(ARG "" "FIXTURE" "SOURCES;DEPS" ${ARGN})
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE
        LOOM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        LOOM_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
    loom_warnings(${name})
    set(fixture)
    if(ARG_FIXTURE)
        set(fixture FIXTURES_REQUIRED ${ARG_FIXTURE})
    endif()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
        PROPERTIES ENVIRONMENT "LOOM_SOURCE_DIR=${PROJECT_SOURCE_DIR}" ${fixture})
endfunction()
