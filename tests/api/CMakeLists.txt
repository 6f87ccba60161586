if(PATCHSEG_BUILD_API)
  patchseg_add_test(test_api SOURCES patchseg_test.cpp LIBS PatchSeg::patchseg PatchSeg::pipeline)
endif()
