# Google Benchmark programs (not tests). docs/benchmarks.md records the figures.
add_executable(solver_bench solver_bench.cc)
target_link_libraries(solver_bench PRIVATE semrec::solvers benchmark::benchmark TBB::tbb)
semrec_project_warnings(solver_bench)

add_executable(dataterm_bench dataterm_bench.cc)
target_link_libraries(dataterm_bench PRIVATE semrec::dataterms semrec::engine benchmark::benchmark TBB::tbb)
# The bench renders its own frames with engine/synth.
semrec_project_warnings(dataterm_bench)
# Optional: compare with Open3D's TSDF when it is installed (never required;
# docs/dependencies.md).
find_package(Open3D QUIET)
if(Open3D_FOUND)
  target_link_libraries(dataterm_bench PRIVATE Open3D::Open3D)
  target_compile_definitions(dataterm_bench PRIVATE SEMREC_HAVE_OPEN3D)
  message(STATUS "dataterm_bench: comparing with Open3D ${Open3D_VERSION}")
endif()

add_executable(stereo_bench stereo_bench.cc)
target_link_libraries(stereo_bench PRIVATE semrec::mvs semrec::engine semrec_opencv benchmark::benchmark TBB::tbb)
semrec_project_warnings(stereo_bench)

add_executable(volume_io_bench volume_io_bench.cc)
target_link_libraries(volume_io_bench PRIVATE semrec::engine benchmark::benchmark)
semrec_project_warnings(volume_io_bench)
