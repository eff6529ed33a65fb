# User-facing programs live here; each subfolder has one job.
add_subdirectory(cli_support)
add_subdirectory(cmd)
add_subdirectory(bus_report)
add_subdirectory(can_hub)
add_subdirectory(can_flood)
if(QUV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
