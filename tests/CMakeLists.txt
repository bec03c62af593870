add_subdirectory(slam)
add_subdirectory(sim)
