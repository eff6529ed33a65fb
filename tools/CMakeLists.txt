# User-facing programs live here; each subfolder has one job.
if(QUV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
