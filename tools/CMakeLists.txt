# User-facing programs live here; each subfolder has one job.
add_subdirectory(cmd)
add_subdirectory(bus_report)
if(QUV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
