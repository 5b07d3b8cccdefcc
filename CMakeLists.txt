# semrec: volumetric semantic 3D reconstruction.
cmake_minimum_required(VERSION 3.25)
project(semrec VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Volumetric semantic 3D reconstruction with learned Wulff-shape priors")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SEMREC_BUILD_TESTS "Build the unit tests" ON)
option(SEMREC_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SEMREC_WERROR "Treat warnings in project code as errors" ON)
set(SEMREC_SANITIZE "" CACHE STRING "Sanitizers for the whole build, e.g. address;undefined")
# libFuzzer harnesses for every reader (tests/fuzz, scripts/fuzz); clang only.
option(SEMREC_FUZZ "Build the libFuzzer harnesses (clang; instruments the whole build)" OFF)

# ccache makes rebuilds on 2 cores bearable; it is optional.
find_program(SEMREC_CCACHE ccache)
if(SEMREC_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${SEMREC_CCACHE}")
  set(CMAKE_C_COMPILER_LAUNCHER "${SEMREC_CCACHE}")
endif()

if(SEMREC_SANITIZE)
  string(REPLACE ";" "," _semrec_san "${SEMREC_SANITIZE}")
  add_compile_options(-fsanitize=${_semrec_san} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${_semrec_san})
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 reports false -Wmaybe-uninitialized inside std::regex and
    # std::function when sanitizers instrument them (any file using <regex>).
    add_compile_options(-Wno-maybe-uninitialized)
  elseif(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    # oneTBB 2021.8's concurrent_hash_map casts its marker 0x3 to a node
    # pointer inside every OpenVDB tree; clang's alignment check reports it
    # (GCC's does not). Not instrumented there; every other report is fatal.
    add_compile_options(-fsanitize-ignorelist=${PROJECT_SOURCE_DIR}/scripts/sanitizer-ignorelist.txt)
  endif()
endif()

if(SEMREC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SEMREC_FUZZ=ON needs clang (e.g. CXX=clang++-14); scripts/fuzz sets it up")
  endif()
  # Coverage for libFuzzer plus ASan/UBSan everywhere; harnesses add -fsanitize=fuzzer.
  # Alignment reports stay recoverable so that tests/fuzz/ubsan.supp can silence
  # oneTBB 2021.8's concurrent_hash_map (it casts the marker 0x3 to a node
  # pointer inside every OpenVDB tree); scripts/fuzz halts on any other report.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fsanitize-recover=alignment -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")

include(GNUInstallDirs)
include(SemrecHelpers)
include(SemrecDependencies)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")

if(SEMREC_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
endif()

# Stages, bottom to top (docs/architecture.md). Each adds one library target.
add_subdirectory(engine)
add_subdirectory(dataterms)
add_subdirectory(priors)
add_subdirectory(solvers)
add_subdirectory(mvs)
add_subdirectory(pipeline)
add_subdirectory(apps)
if(SEMREC_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

if(SEMREC_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(SEMREC_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# find_package(semrec) for other projects.
include(CMakePackageConfigHelpers)
install(EXPORT semrecTargets NAMESPACE semrec:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/semrec)
configure_package_config_file(cmake/semrecConfig.cmake.in
  "${PROJECT_BINARY_DIR}/semrecConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/semrec)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/semrecConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/semrecConfig.cmake"
              "${PROJECT_BINARY_DIR}/semrecConfigVersion.cmake"
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/semrec)
