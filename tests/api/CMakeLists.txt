# The public API against the pipeline it wraps. Instrumented builds leave it
# out: libpatchseg carries its own copy of every layer, so the test would hold
# two instrumented copies of each global, which AddressSanitizer's
# one-definition check may report although neither copy is shared.
if(PATCHSEG_BUILD_API AND NOT PATCHSEG_SANITIZE AND NOT PATCHSEG_FUZZ)
  patchseg_add_test(test_api SOURCES patchseg_test.cpp LIBS PatchSeg::patchseg PatchSeg::pipeline)
endif()
