# Google Benchmark programs (not tests). docs/benchmarks.md records the figures.
add_executable(solver_bench solver_bench.cc)
target_link_libraries(solver_bench PRIVATE semrec::solvers benchmark::benchmark TBB::tbb)
semrec_project_warnings(solver_bench)

add_executable(dataterm_bench dataterm_bench.cc)
target_link_libraries(dataterm_bench PRIVATE semrec::dataterms semrec::engine benchmark::benchmark TBB::tbb)
# The bench renders its own frames with engine/synth.
semrec_project_warnings(dataterm_bench)

add_executable(stereo_bench stereo_bench.cc)
target_link_libraries(stereo_bench PRIVATE semrec::mvs semrec::engine benchmark::benchmark TBB::tbb)
semrec_project_warnings(stereo_bench)

add_executable(volume_io_bench volume_io_bench.cc)
target_link_libraries(volume_io_bench PRIVATE semrec::engine benchmark::benchmark)
semrec_project_warnings(volume_io_bench)
