ptisim_add_test(sim_scene_gltf_io_test SRCS gltf_io_test.cc LINK sim_scene)
ptisim_add_test(sim_scene_textures_test SRCS textures_test.cc LINK sim_scene ptisim::opencv)
ptisim_add_test(sim_scene_scene_io_test SRCS scene_io_test.cc LINK sim_scene)
ptisim_add_test(sim_scene_gltf_checks_test SRCS gltf_checks_test.cc LINK sim_scene)
