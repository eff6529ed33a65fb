# Real SocketCAN on vcan0. tools/vcan-vm.sh runs the test here when this kernel has vcan
# (or can create vcan0), otherwise in a throwaway qemu VM booting Debian's stock kernel
# (software emulation; a few seconds once its cache is warm, see tools/vcan-vm/README.md).
# Test binaries that go into the VM are linked statically: the guest is a bare busybox rootfs.
add_executable(vcan_can_echo can_echo.cpp)
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")  # a sanitizer runtime cannot be linked statically
  target_link_options(vcan_can_echo PRIVATE -static)
endif()

add_test(NAME socketcan.vm_can_echo
         COMMAND bash ${PROJECT_SOURCE_DIR}/tools/vcan-vm.sh
                 --copy $<TARGET_FILE:vcan_can_echo> -- $<TARGET_FILE:vcan_can_echo>)
# A cold cache (apt-get update, kernel download, first boot) takes about 20 s; the script's
# own limit is 600 s (its --timeout), so ctest's limit sits above it.
set_tests_properties(socketcan.vm_can_echo PROPERTIES LABELS socketcan TIMEOUT 660)
