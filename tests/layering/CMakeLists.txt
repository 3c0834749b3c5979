# The layering of ARCHITECTURE.md, enforced: every #include of a module's,
# a tool's or a test's file against the dependencies its CMake target declares
# (check_layers.py says how), and the checker's own test on small fake trees
# (check_layers_test.py). Python 3 standard library only; no build needed.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME layering.check
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py --root ${PROJECT_SOURCE_DIR})
add_test(NAME layering.checker_test
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layers_test.py)
set_tests_properties(layering.check layering.checker_test PROPERTIES LABELS lint TIMEOUT 60)
