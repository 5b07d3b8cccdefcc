# solvers: the convex multi-label primal-dual solver (docs/solver.md).
semrec_add_library(solvers
  SOURCES labeling_problem.cc solver_options.cc checkpoint.cc kernel_context.cc kernels.cc
          block_passes.cc block_passes_avx2.cc block_passes_avx512.cc two_label_kernels.cc
          solver.cc
  HEADERS labeling_problem.h solver_options.h solver_state.h solver.h
  PUBLIC_DEPS semrec::priors semrec::engine TBB::tbb
  PRIVATE_DEPS Imath::Imath)
# sqrt without errno and comparisons without FP-trap semantics let the block
# passes vectorise (GCC 12 will not if-convert the clamps otherwise); nothing
# reads errno or FP exception flags. Neither changes a computed value.
set_source_files_properties(block_passes.cc block_passes_avx2.cc block_passes_avx512.cc PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
