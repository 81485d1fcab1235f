add_library(multizoom_io h5.cpp snapshot.cpp checkpoint.cpp info.cpp boundary.cpp)
target_include_directories(multizoom_io PUBLIC include PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(multizoom_io PUBLIC multizoom_core PRIVATE ${HDF5_C_LIBRARIES} multizoom_warnings)
target_compile_definitions(multizoom_io PRIVATE ${HDF5_DEFINITIONS})
