file(GLOB _pipeline_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc")
# SameLabelsForAnyThreadCount: 1.8 min under ASan; determinism is checked
# there by the Determinism.* app tests.
semrec_add_test(pipeline_test SOURCES ${_pipeline_tests} DEPS semrec::pipeline TBB::tbb SQLite::SQLite3
  SANITIZER_HEAVY "ReconstructTest.SameLabelsForAnyThreadCount")
