# Radiative cooling: the KWH96 primordial rate set in collisional ionisation equilibrium (the
# cooling module of issue 16 builds on it).
add_library(multizoom_cooling kwh96.cpp)
target_include_directories(multizoom_cooling PUBLIC include)
target_link_libraries(multizoom_cooling PRIVATE multizoom_warnings)
