# Cross build: the core's unit tests as a bare-metal image for QEMU's MPS2 AN386 board (Cortex-M4,
# FPU), printing through semihosting (newlib rdimon), plus a size report of the core library.
find_program(HOOV_QEMU qemu-system-arm REQUIRED)
find_program(HOOV_SIZE arm-none-eabi-size REQUIRED)
target_sources(hoov_core_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cross/startup_mps2.c)
target_link_options(hoov_core_tests PRIVATE -T${CMAKE_CURRENT_SOURCE_DIR}/cross/mps2_an386.ld
                    --specs=nano.specs --specs=rdimon.specs -Wl,-Map=hoov_core_tests.map)
target_link_libraries(hoov_core_tests PRIVATE m)
set_target_properties(hoov_core_tests PROPERTIES SUFFIX ".elf")
add_test(NAME hoov_core_tests_qemu
         COMMAND ${HOOV_QEMU} -M mps2-an386 -cpu cortex-m4 -nographic -monitor none -serial none
                 -semihosting-config enable=on,target=native -kernel $<TARGET_FILE:hoov_core_tests>)
set_tests_properties(hoov_core_tests_qemu PROPERTIES TIMEOUT 120
                     PASS_REGULAR_EXPRESSION "hoov core tests: [0-9]+ checks, 0 failed")
add_custom_target(core_size ALL
                  COMMAND ${HOOV_SIZE} -t $<TARGET_FILE:hoov_core>
                  DEPENDS hoov_core COMMENT "Cortex-M4F size of the portable core (text = flash, data+bss = RAM)")

# Flash of the whole core as linked (libc/libm helpers included) = probe - baseline.
foreach(probe core base)
  add_executable(size_probe_${probe} ${CMAKE_CURRENT_SOURCE_DIR}/cross/size_probe.c)
  set_target_properties(size_probe_${probe} PROPERTIES SUFFIX ".elf")
  target_link_options(size_probe_${probe} PRIVATE -T${CMAKE_CURRENT_SOURCE_DIR}/cross/mps2_an386.ld
                      --specs=nano.specs --specs=nosys.specs -Wl,--gc-sections -Wl,-e,main)
  target_compile_options(size_probe_${probe} PRIVATE ${HOOV_WARN})
endforeach()
target_compile_definitions(size_probe_core PRIVATE HOOV_SIZE_PROBE_CORE)
target_link_libraries(size_probe_core PRIVATE hoov_core m)
add_custom_target(probe_size ALL COMMAND ${HOOV_SIZE} size_probe_base.elf size_probe_core.elf
                  DEPENDS size_probe_core size_probe_base)
