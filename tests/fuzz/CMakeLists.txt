# libFuzzer targets, one per parser (PTISIM_FUZZ; tools/fuzz builds, seeds
# and runs them). fuzz_TARGET is the program, TARGET_fuzz.cc its source.
ptisim_add_library(ptisim_fuzz_util SRCS fuzz_util.cc)
ptisim_add_test(fuzz_util_test SRCS fuzz_util_test.cc LINK ptisim_fuzz_util slam_core)
