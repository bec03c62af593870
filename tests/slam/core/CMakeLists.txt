ptisim_add_test(slam_core_camera_test SRCS camera_test.cc LINK slam_core)
ptisim_add_test(slam_core_transform_test SRCS transform_test.cc LINK slam_core)
ptisim_add_test(slam_core_image_io_test SRCS image_io_test.cc LINK slam_core)
ptisim_add_test(slam_core_geodetic_test SRCS geodetic_test.cc LINK slam_core)
ptisim_add_test(slam_core_yaml_reader_test SRCS yaml_reader_test.cc LINK slam_core)
ptisim_add_test(slam_core_sequence_test SRCS sequence_test.cc LINK slam_core)
ptisim_add_test(slam_core_orbslam_settings_test SRCS orbslam_settings_test.cc LINK slam_core)
ptisim_add_test(slam_core_output_dir_test SRCS output_dir_test.cc LINK slam_core)
ptisim_add_test(slam_core_json_text_test SRCS json_text_test.cc LINK slam_core)
ptisim_add_test(slam_core_gnss_test SRCS gnss_test.cc LINK slam_core)
if(PTISIM_SANITIZE)
  # OpenImageIO leaks an error string when libpng longjmps out of a corrupt
  # file (the test feeds it some); full unwinding lets the suppression match.
  set_tests_properties(slam_core_image_io_test PROPERTIES ENVIRONMENT
    "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:fast_unwind_on_malloc=0;LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tools/lsan.supp")
endif()
ptisim_add_test(slam_core_field_docs_test SRCS field_docs_test.cc LINK slam_core)
