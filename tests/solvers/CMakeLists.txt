# Boost.Graph (header-only part) gives the max-flow ground truth for binary problems.
semrec_add_test(solvers_test
  SOURCES options_test.cc maxflow_test.cc exhaustive_test.cc reference_test.cc state_test.cc
          passes_test.cc half_test.cc initial_primal_test.cc polytope_test.cc
          reference_solver.cc
  DEPS semrec::solvers Eigen3::Eigen TBB::tbb Imath::Imath
  # 2-2.5 min each under ASan (scripts/test-sanitizers); the three- and
  # reversed-label polytope tests still run there.
  SANITIZER_HEAVY "VoxelPolytopes.UniformFieldOnTwoTransitionsEqualsThePolytopePriors:VoxelPolytopes.UniformFieldEqualsThePolytopePriorTwoLabels")
# Boost.Graph's edge iterators trip GCC 12's -Wmaybe-uninitialized (false positive).
set_source_files_properties(maxflow_test.cc PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")
