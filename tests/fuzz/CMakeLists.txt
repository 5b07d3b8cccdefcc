# libFuzzer harnesses, one per reader (SEMREC_FUZZ=ON, clang). scripts/fuzz
# builds and runs them; tests/fuzz/corpus/<reader>/ holds each seed corpus.
add_library(semrec_fuzz_support STATIC fuzz_support.cc)
target_include_directories(semrec_fuzz_support PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(semrec_fuzz_support PUBLIC semrec::engine)
semrec_project_warnings(semrec_fuzz_support)

set(SEMREC_FUZZ_HARNESSES)
# semrec_add_fuzzer(<reader> DEPS ...): builds fuzz_<reader> from <reader>_fuzz.cc.
function(semrec_add_fuzzer reader)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(fuzz_${reader} ${reader}_fuzz.cc ${ARG_SOURCES})
  target_link_libraries(fuzz_${reader} PRIVATE semrec_fuzz_support ${ARG_DEPS})
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  semrec_project_warnings(fuzz_${reader})
  set(SEMREC_FUZZ_HARNESSES ${SEMREC_FUZZ_HARNESSES} fuzz_${reader} PARENT_SCOPE)
endfunction()

semrec_add_fuzzer(colmap_text)
semrec_add_fuzzer(colmap_binary)
semrec_add_fuzzer(colmap_dense)
semrec_add_fuzzer(exr)
semrec_add_fuzzer(pfm)
semrec_add_fuzzer(ply)
semrec_add_fuzzer(obj)
semrec_add_fuzzer(mesh_import)
semrec_add_fuzzer(cityjson)
semrec_add_fuzzer(prior_file DEPS semrec::priors)
semrec_add_fuzzer(json_config SOURCES ${PROJECT_SOURCE_DIR}/apps/json_config.cc DEPS CLI11::CLI11)
semrec_add_fuzzer(vdb)
semrec_add_fuzzer(label_png)
semrec_add_fuzzer(label_set)
semrec_add_fuzzer(strecha)
semrec_add_fuzzer(middlebury)
semrec_add_fuzzer(object_prior DEPS semrec::priors)
semrec_add_fuzzer(model_description DEPS semrec::mvs)

# Writes the seed corpora with semrec's own writers (run by scripts/fuzz --seeds).
add_executable(fuzz_make_corpus make_corpus.cc)
target_link_libraries(fuzz_make_corpus PRIVATE semrec_fuzz_support semrec::priors)
semrec_project_warnings(fuzz_make_corpus)

add_custom_target(fuzzers DEPENDS ${SEMREC_FUZZ_HARNESSES})
