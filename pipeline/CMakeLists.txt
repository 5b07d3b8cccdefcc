# pipeline: orchestration of the stages (reconstruct, demo, bench). The only
# library that knows them all.
semrec_add_library(pipeline
  SOURCES bench.cc bench_report.cc bench_suite.cc coarse_to_fine.cc demo.cc grid_choice.cc memory_estimate.cc object_placement.cc object_pose_estimate.cc photo_reconstruct.cc photo_workspace.cc reconstruct.cc reconstruct_options.cc slices.cc
  HEADERS bench.h bench_report.h bench_suite.h coarse_to_fine.h demo.h grid_choice.h memory_estimate.h object_placement.h object_pose_estimate.h photo_reconstruct.h photo_workspace.h reconstruct.h slices.h
  PUBLIC_DEPS semrec::mvs semrec::dataterms semrec::solvers semrec::priors semrec::engine)
if(SEMREC_SANITIZE)
  # GCC 12 reports a false -Wmaybe-uninitialized inside std::regex when
  # sanitizers instrument it.
  set_source_files_properties(bench_suite.cc PROPERTIES COMPILE_OPTIONS $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
endif()
