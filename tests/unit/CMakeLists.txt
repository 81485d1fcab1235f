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
multizoom_unit_test(test_config multizoom_config multizoom_run)  # run_schema, parse_run_config
# Schema.ConfigurationPageMatchesTheSchema reads docs/configuration.md and the generated block's
# definition (apps/multizoom/docs_configuration.hpp, shared with `multizoom docs configuration`).
target_compile_definitions(test_config PRIVATE MULTIZOOM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(test_config PRIVATE ${PROJECT_SOURCE_DIR}/apps/multizoom)
multizoom_unit_test(test_gravity multizoom_gravity)
multizoom_unit_test(test_run multizoom_run multizoom_io)
multizoom_unit_test(test_ics multizoom_ics)
multizoom_unit_test(test_sph_kernel multizoom_sph)
multizoom_unit_test(test_sph_density multizoom_sph)
multizoom_unit_test(test_sph_forces multizoom_sph)
multizoom_unit_test(test_sph_ghosts multizoom_sph)
multizoom_unit_test(test_sph_comoving multizoom_sph)
multizoom_unit_test(test_sph_pair_loops multizoom_sph)
target_include_directories(test_sph_pair_loops PRIVATE ${PROJECT_SOURCE_DIR}/src/sph)  # private
multizoom_unit_test(test_octree multizoom_octree)

# test_io writes broken files and reads GADGET-4's own files independently with the HDF5 C API.
multizoom_unit_test(test_io multizoom_io ${HDF5_C_LIBRARIES})
target_include_directories(test_io PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(test_io PRIVATE ${HDF5_DEFINITIONS}
                           MULTIZOOM_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")

# Tree gravity and Ewald summation. The periodic tests use the 64-interval Ewald table, computed
# once (a few seconds) and cached in the build tree rather than the user's ~/.cache. test_glass
# makes a small glass with the periodic tree (the 32-interval table).
set(MULTIZOOM_TEST_CACHE ${CMAKE_CURRENT_BINARY_DIR}/cache)
foreach(name test_tree test_ewald test_glass)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE multizoom_gravity multizoom_ics GTest::gtest_main multizoom_warnings)
  gtest_discover_tests(${name} PROPERTIES LABELS unit ENVIRONMENT "MULTIZOOM_CACHE=${MULTIZOOM_TEST_CACHE}"
                       DISCOVERY_TIMEOUT 60)
endforeach()

# The acceptance cases of the tree solver at full size (Hernquist N = 1e5, lambs30k, the GADGET-4
# z = 0 box), printing the error tables: label `long` (ctest -L long; scripts/test skips it, .ci/run
# runs it).
add_executable(test_tree_accuracy test_tree_accuracy.cpp)
target_link_libraries(test_tree_accuracy PRIVATE multizoom_gravity multizoom_ics multizoom_io
                      ${HDF5_C_LIBRARIES} GTest::gtest_main multizoom_warnings)
target_include_directories(test_tree_accuracy PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(test_tree_accuracy PRIVATE ${HDF5_DEFINITIONS}
                           MULTIZOOM_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
gtest_discover_tests(test_tree_accuracy PROPERTIES LABELS long ENVIRONMENT
                     "MULTIZOOM_CACHE=${MULTIZOOM_TEST_CACHE}" TIMEOUT 1800 DISCOVERY_TIMEOUT 60)
multizoom_unit_test(test_zeldovich multizoom_ics multizoom_powerspectrum)

# The cosmology component; the growth tests use GSL's hypergeometric function as a reference.
multizoom_unit_test(test_cosmology multizoom_cosmology)
multizoom_unit_test(test_cosmology_growth multizoom_cosmology GSL::gsl)
multizoom_unit_test(test_cosmology_params multizoom_cosmology)
multizoom_unit_test(test_zoom multizoom_zoom multizoom_io)
multizoom_unit_test(test_zoom_sources multizoom_zoom multizoom_io multizoom_gravity)
# The module seam: field table, counter-based random numbers, module state, registry, active sets.
multizoom_unit_test(test_module multizoom_run multizoom_io multizoom_none multizoom_sph)
# Cooling rates (KWH96) against the Wiersma et al. 2009 CIE table (data/cooling).
multizoom_unit_test(test_cooling multizoom_cooling)
target_compile_definitions(test_cooling PRIVATE MULTIZOOM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The tabulated cooling models (kwh96, wss09) and their exact integration.
multizoom_unit_test(test_cooling_table multizoom_cooling)
target_compile_definitions(test_cooling_table PRIVATE MULTIZOOM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Sticky particles: the collision laws, the swept test, a cloud against brute force and kinetic theory.
multizoom_unit_test(test_sticky multizoom_sticky multizoom_module)
# KWH96 against an independent evaluation of the published formulas (tests/data/cooling).
multizoom_unit_test(test_kwh96_reference multizoom_cooling)
target_compile_definitions(test_kwh96_reference PRIVATE MULTIZOOM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
