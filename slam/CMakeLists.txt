# Layer order (each depends only on those above it):
# core -> geometry -> optim; eval; semantic; geo; bow -> map -> frontend -> mapping -> loop -> pipeline
add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(optim)
add_subdirectory(eval)
add_subdirectory(semantic)
add_subdirectory(geo)
add_subdirectory(bow)
add_subdirectory(map)
add_subdirectory(frontend)
add_subdirectory(mapping)
add_subdirectory(loop)
add_subdirectory(pipeline)
