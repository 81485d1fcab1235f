# Unit tests: one GoogleTest executable per component, every test case registered with ctest under
# the label `unit` (ctest -L unit). The whole suite runs in a few seconds (well under a minute with
# AddressSanitizer on 2 cores).
include(GoogleTest)

# multizoom_unit_test(NAME LIBRARIES...): NAME.cpp linked against LIBRARIES and gtest_main.
function(multizoom_unit_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main multizoom_warnings)
  gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endfunction()

multizoom_unit_test(test_core multizoom_core)
multizoom_unit_test(test_config multizoom_config multizoom_leapfrog)  # run_schema, parse_run_config
multizoom_unit_test(test_gravity multizoom_gravity)
multizoom_unit_test(test_leapfrog multizoom_leapfrog multizoom_io)
multizoom_unit_test(test_ics multizoom_ics)

# test_io writes broken files and reads GADGET-4's own files independently with the HDF5 C API.
multizoom_unit_test(test_io multizoom_io ${HDF5_C_LIBRARIES})
target_include_directories(test_io PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(test_io PRIVATE ${HDF5_DEFINITIONS}
                           MULTIZOOM_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
