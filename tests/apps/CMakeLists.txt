# End-to-end tests of the semrec binary (they run it as a user would).
file(GLOB _app_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc")
if(_app_tests)
  # The whole-run kill test: 3.6 min under ASan; the data-term kill test runs
  # there and resumes the same way.
  semrec_add_test(apps_test SOURCES ${_app_tests} DEPS semrec::engine SQLite::SQLite3
    SANITIZER_HEAVY "KillResume.ResumedRunsEndWithTheLabelsOfAnUninterruptedRun")
  add_dependencies(apps_test semrec)
  # Committed inputs the app tests read (the network descriptions in mvs/models/).
  target_compile_definitions(apps_test PRIVATE SEMREC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
