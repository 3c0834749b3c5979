# Common compile settings for every conetrack target.
function(conetrack_target_settings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  if(CONETRACK_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# conetrack_module(NAME SOURCES ... DEPS ... PRIVATE_DEPS ...): library
# conetrack_NAME with alias conetrack::NAME. DEPS (passed on to users) and
# PRIVATE_DEPS (not passed on, and not for public headers) state the layering
# of ARCHITECTURE.md. Every module has the whole include/ on its include path,
# so the compiler and the linker do not enforce it: a header of an undeclared
# module compiles, and its inline code links. The test layering.check
# (tests/layering/check_layers.py) does: it reads these calls and fails on
# any #include of a module or third-party library the target does not see.
function(conetrack_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(conetrack_${name} STATIC ${ARG_SOURCES})
  add_library(conetrack::${name} ALIAS conetrack_${name})
  target_include_directories(conetrack_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(conetrack_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  conetrack_target_settings(conetrack_${name})
endfunction()

# conetrack_test(NAME SOURCES ... DEPS ... [LABELS ...]): one GoogleTest binary,
# registered with ctest test by test.
function(conetrack_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} conetrack_testing GTest::gtest GTest::gmock GTest::gtest_main)
  conetrack_target_settings(${name})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  set(props TIMEOUT ${ARG_TIMEOUT})
  if(ARG_LABELS)
    list(APPEND props LABELS "${ARG_LABELS}")
  endif()
  gtest_discover_tests(${name}
    PROPERTIES ${props}
    DISCOVERY_TIMEOUT 60)
endfunction()
