# Tests mirror the modules. Real data from ../shared/data is optional: tests
# that need it call SEMREC_REQUIRE_SHARED_DATA and skip when it is absent.
get_filename_component(_semrec_default_shared "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)
set(SEMREC_SHARED_DATA "${_semrec_default_shared}" CACHE PATH
    "Folder with the real datasets (tests skip when absent)")

add_library(semrec_test_support STATIC support/test_support.cc)
target_include_directories(semrec_test_support PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(semrec_test_support PUBLIC GTest::gtest semrec::engine)
semrec_project_warnings(semrec_test_support)

add_subdirectory(engine)
add_subdirectory(dataterms)
add_subdirectory(priors)
add_subdirectory(solvers)
add_subdirectory(mvs)
add_subdirectory(pipeline)
add_subdirectory(apps)

# Layers only point down (docs/architecture.md).
add_test(NAME architecture.layers COMMAND "${PROJECT_SOURCE_DIR}/scripts/check-layers")
