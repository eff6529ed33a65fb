# User-facing programs live here; each subfolder has one job.
add_subdirectory(cmd)
if(QUV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
