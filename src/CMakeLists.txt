add_subdirectory(core)
add_subdirectory(config)
add_subdirectory(io)
add_subdirectory(octree)
add_subdirectory(sph)
add_subdirectory(gravity)
add_subdirectory(leapfrog)
add_subdirectory(ics)

