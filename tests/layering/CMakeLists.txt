# The layering of ARCHITECTURE.md, enforced: every #include of a module's,
# a tool's or a test's file against the dependencies its CMake target declares
# (check_layers.py says how). Python 3 standard library only; no build needed.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layering.check
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py --root ${PROJECT_SOURCE_DIR})
set_tests_properties(layering.check PROPERTIES LABELS lint TIMEOUT 60)
