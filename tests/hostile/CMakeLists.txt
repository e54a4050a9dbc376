# The hostile-input sweep (tests/hostile/sweep.py, docs/fuzzing.md): every generated bad input
# through the real `mien`, each under a timeout and an address-space limit, and the abuses of
# `mien serve` over a socket and --stdio. Fails on any crash, hang, runaway memory, bad input
# accepted, exit code other than 2, or rejection outside the one wording.
find_package(Python3 COMPONENTS Interpreter)
if(NOT MIEN_BUILD_TESTS OR NOT Python3_Interpreter_FOUND OR NOT TARGET mien)
  return()
endif()
add_test(NAME hostile_sweep
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/sweep.py --mien $<TARGET_FILE:mien> --jobs 2)
set_tests_properties(hostile_sweep PROPERTIES LABELS agent ENVIRONMENT "${mien_test_environment}" TIMEOUT 600)
