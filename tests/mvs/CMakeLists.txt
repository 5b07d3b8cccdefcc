# One test binary per mvs area: tests/mvs/<area>/*_test.cc.
file(GLOB _areas LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
list(SORT _areas)
foreach(dir ${_areas})
  if(IS_DIRECTORY ${dir})
    get_filename_component(area ${dir} NAME)
    file(GLOB _tests CONFIGURE_DEPENDS "${dir}/*_test.cc")
    if(_tests)
      # The real COLMAP on real photos (about a minute; under ASan several).
      set(_heavy "")
      if(area STREQUAL "sfm")
        set(_heavy SANITIZER_HEAVY "ColmapReproducible.*")
      endif()
      semrec_add_test(mvs_${area}_test SOURCES ${_tests} DEPS semrec::mvs semrec_opencv_dnn TBB::tbb SQLite::SQLite3
        ${_heavy})
      # Tests read the repository's own files (mvs/models/*.json).
      target_compile_definitions(mvs_${area}_test PRIVATE SEMREC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    endif()
  endif()
endforeach()
