# Helpers that give every stage the same shape: one library target per stage,
# project warnings as errors, headers addressed from the repository root
# ("engine/core/errors.h"), installed under include/semrec.

set(SEMREC_WARNINGS -Wall -Wextra -Wpedantic -Wno-unused-parameter)

function(semrec_project_warnings target)
  target_compile_options(${target} PRIVATE ${SEMREC_WARNINGS})
  if(SEMREC_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# semrec_add_library(NAME SOURCES a.cc b.cc HEADERS a.h PUBLIC_DEPS x PRIVATE_DEPS y)
function(semrec_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;HEADERS;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(semrec_${name} ${ARG_SOURCES} ${ARG_HEADERS})
  add_library(semrec::${name} ALIAS semrec_${name})
  set_target_properties(semrec_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME semrec_${name})
  target_include_directories(semrec_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/semrec>)
  target_link_libraries(semrec_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  semrec_project_warnings(semrec_${name})
  install(TARGETS semrec_${name} EXPORT semrecTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  foreach(h ${ARG_HEADERS})
    file(RELATIVE_PATH rel "${PROJECT_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/${h}")
    get_filename_component(dir "${rel}" DIRECTORY)
    install(FILES ${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/semrec/${dir})
  endforeach()
endfunction()

# semrec_add_test(NAME SOURCES a_test.cc DEPS semrec::engine
#                  [SANITIZER_HEAVY "Suite.Test:Other.*"])
# One gtest binary; each TEST becomes its own ctest entry. Tests find the
# shared real data through SEMREC_SHARED_DATA (skip when it is absent).
# SANITIZER_HEAVY (a gtest filter) labels those tests `sanitizer-heavy`:
# scripts/test-sanitizers skips them (and lists them), scripts/test runs them.
function(semrec_add_test name)
  cmake_parse_arguments(ARG "" "SANITIZER_HEAVY" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} semrec_test_support GTest::gtest GTest::gmock GTest::gtest_main)
  semrec_project_warnings(${name})
  if(ARG_SANITIZER_HEAVY)
    gtest_discover_tests(${name}
      WORKING_DIRECTORY "${PROJECT_BINARY_DIR}"
      TEST_FILTER "-${ARG_SANITIZER_HEAVY}"
      PROPERTIES ENVIRONMENT "SEMREC_SHARED_DATA=${SEMREC_SHARED_DATA}"
      DISCOVERY_TIMEOUT 60)
    gtest_discover_tests(${name}
      WORKING_DIRECTORY "${PROJECT_BINARY_DIR}"
      TEST_FILTER "${ARG_SANITIZER_HEAVY}"
      PROPERTIES ENVIRONMENT "SEMREC_SHARED_DATA=${SEMREC_SHARED_DATA}" LABELS sanitizer-heavy
      DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${name}
      WORKING_DIRECTORY "${PROJECT_BINARY_DIR}"
      PROPERTIES ENVIRONMENT "SEMREC_SHARED_DATA=${SEMREC_SHARED_DATA}"
      DISCOVERY_TIMEOUT 60)
  endif()
endfunction()
