# The MCU images come from the stm32f405 preset's own tree (the cross toolchain); building them is
# the setup of every test that uses one (labels firmware, qemu, pil).
set(QUV_STM32F405_BUILD ${PROJECT_SOURCE_DIR}/build/stm32f405)
add_test(NAME firmware.build_stm32f405
         COMMAND bash -c "cmake --preset stm32f405 >/dev/null && cmake --build --preset stm32f405"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(firmware.build_stm32f405 PROPERTIES FIXTURES_SETUP stm32f405_images
                     LABELS "firmware;qemu;pil" TIMEOUT 1800)
# The Cortex-M3 images (preset stm32f205, QEMU netduino2): built, so that the preset does not rot
# before its fixed-point tests come (issue 7); tools/insn-count.sh --target stm32f205 [--scalar fixed].
add_test(NAME firmware.build_stm32f205
         COMMAND bash -c "cmake --preset stm32f205 >/dev/null && cmake --build --preset stm32f205"
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(firmware.build_stm32f205 PROPERTIES LABELS firmware TIMEOUT 1800)

# The flight images themselves (label firmware): what they must never contain, and their size.
foreach(image quv-fc-stm32f405 quv-fc-netduinoplus2)
  add_test(NAME firmware.${image}.contents
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_image.sh ${QUV_STM32F405_BUILD}/bin/${image}.elf
                   ${QUV_STM32F405_BUILD})
  set_tests_properties(firmware.${image}.contents PROPERTIES LABELS firmware FIXTURES_REQUIRED stm32f405_images)
endforeach()
# The checker finds what it looks for: the measurement image is built with semihosting.
add_test(NAME firmware.check_finds_semihosting
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_image.sh
                 ${QUV_STM32F405_BUILD}/bin/quv-insn-bench-netduinoplus2.elf ${QUV_STM32F405_BUILD})
set_tests_properties(firmware.check_finds_semihosting PROPERTIES LABELS firmware WILL_FAIL TRUE
                     FIXTURES_REQUIRED stm32f405_images)
# The stack bound is each image's own: the QEMU image defines no CAN handler, so the board's must
# not be counted in it (image_report.py once merged the call graphs of every image in the tree).
add_test(NAME firmware.stack_bound_is_per_image
         COMMAND bash -c "out=$(python3 ${PROJECT_SOURCE_DIR}/tools/firmware/image_report.py ${QUV_STM32F405_BUILD}/bin/quv-fc-netduinoplus2.elf --flash 1048576 --ram 131072 --callgraph-dir ${QUV_STM32F405_BUILD}) && echo \"$out\" && echo \"$out\" | grep -q USART1_IRQHandler && ! echo \"$out\" | grep -q CAN1_")
set_tests_properties(firmware.stack_bound_is_per_image PROPERTIES LABELS firmware FIXTURES_REQUIRED stm32f405_images)
