add_library(multizoom_ics plummer.cpp random.cpp shock_tube.cpp spectrum.cpp zeldovich.cpp
            pancake.cpp cosmo_ics.cpp glass.cpp glass_quality.cpp sedov.cpp evrard.cpp multilevel.cpp)
target_include_directories(multizoom_ics PUBLIC include)
target_link_libraries(multizoom_ics PUBLIC multizoom_core multizoom_config multizoom_cosmology PRIVATE PkgConfig::FFTW3 GSL::gsl
                      multizoom_gravity multizoom_octree multizoom_warnings)
