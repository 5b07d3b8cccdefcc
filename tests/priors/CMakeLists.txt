semrec_add_test(priors_test SOURCES builtin_priors_test.cc wulff_shape_test.cc prior_file_test.cc sphere_integral_test.cc train_prior_test.cc prior_plot_test.cc
                object_prior_test.cc object_prior_io_test.cc DEPS semrec::priors OpenVDB::openvdb)
# Inputs the fuzz harnesses found, committed as they were (tests/fuzz/regressions/).
target_compile_definitions(priors_test PRIVATE
  SEMREC_FUZZ_REGRESSIONS_DIR="${PROJECT_SOURCE_DIR}/tests/fuzz/regressions")
