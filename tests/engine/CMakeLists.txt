# One test binary per engine area: tests/engine/<area>/*_test.cc.
file(GLOB _areas LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
list(SORT _areas)
foreach(dir ${_areas})
  if(IS_DIRECTORY ${dir})
    get_filename_component(area ${dir} NAME)
    file(GLOB _tests CONFIGURE_DEPENDS "${dir}/*_test.cc")
    if(_tests)
      semrec_add_test(engine_${area}_test SOURCES ${_tests}
                      DEPS semrec::engine OpenVDB::openvdb OpenEXR::OpenEXR semrec_opencv)
    endif()
  endif()
endforeach()

# Inputs the fuzz harnesses found, committed as they were (tests/fuzz/regressions/).
foreach(t engine_volume_test engine_image_test)
  target_compile_definitions(${t} PRIVATE
    SEMREC_FUZZ_REGRESSIONS_DIR="${PROJECT_SOURCE_DIR}/tests/fuzz/regressions")
endforeach()
