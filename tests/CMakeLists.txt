# Unit tests (GoogleTest, one executable per component) and integration tests (the executable driven
# end to end, checked by Python scripts with Debian's numpy/h5py/yt). Labels: `unit`, `integration`,
# `long` (physics runs that .ci/run skips: ctest -LE long).
find_package(GTest REQUIRED)
set(MULTIZOOM_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with Debian's numpy, h5py, yt")
set(MULTIZOOM_DATA ${CMAKE_SOURCE_DIR}/../shared/data CACHE PATH "Reference data (shared/data)")
add_subdirectory(unit)
add_subdirectory(integration)
