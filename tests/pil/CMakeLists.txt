# Processor-in-the-loop (label pil): the flight-controller image in QEMU against the plant on the
# host, over SLCAN and quv-can-hub. The image comes from tests/firmware_image's fixture.
set(QUV_STM32F405_BIN ${PROJECT_SOURCE_DIR}/build/stm32f405/bin)

# Byte for byte the trajectory of the host build of the same app, for the depth steps (eq. 38,
# 20 s) and 60 s of the helix. Exact because the flags allow it: -ffp-contract=off on the target,
# SSE arithmetic without FMA on the host, and the float law's transcendental functions our own
# (control/include/quv/control/portable_math.hpp) rather than each C library's.
foreach(run "depth;20" "helix;60")
  list(GET run 0 scenario)
  list(GET run 1 seconds)
  add_test(NAME pil.${scenario}_${seconds}s_identical_to_host
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pil_run.sh ${CMAKE_BINARY_DIR}/bin
                   ${QUV_STM32F405_BIN}/quv-fc-netduinoplus2.elf ${CMAKE_CURRENT_BINARY_DIR}/${scenario} ${scenario}
                   ${seconds} --exact)
  set_tests_properties(pil.${scenario}_${seconds}s_identical_to_host PROPERTIES
                       LABELS pil TIMEOUT 900 FIXTURES_REQUIRED stm32f405_images)
endforeach()

# The same on the compact navigation message (4 frames, scaled integers): the image's receive path
# of fast loops, against the host's.
add_test(NAME pil.helix_60s_compact_identical_to_host
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/pil_run.sh ${CMAKE_BINARY_DIR}/bin
                 ${QUV_STM32F405_BIN}/quv-fc-netduinoplus2.elf ${CMAKE_CURRENT_BINARY_DIR}/helix_compact helix 60 --exact)
set_tests_properties(pil.helix_60s_compact_identical_to_host PROPERTIES
                     LABELS pil TIMEOUT 900 FIXTURES_REQUIRED stm32f405_images ENVIRONMENT NAV_MESSAGE=compact)
