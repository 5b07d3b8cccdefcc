# The one `semrec` binary: option parsing and dispatch only.
file(GLOB _semrec_app_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
add_executable(semrec ${_semrec_app_sources})
target_link_libraries(semrec PRIVATE semrec::pipeline semrec::mvs CLI11::CLI11 TBB::tbb)
semrec_project_warnings(semrec)
install(TARGETS semrec EXPORT semrecTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
