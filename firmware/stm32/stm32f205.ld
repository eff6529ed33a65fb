/* STM32F205RG (RM0033 section 2.3): 1 MiB flash at 0x08000000, 128 KiB of contiguous SRAM1+SRAM2
 * at 0x20000000. QEMU's netduino2 models this chip; the Cortex-M3 images (preset stm32f205). */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1024K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}
__stack_size = DEFINED(__stack_size) ? __stack_size : 8K;
INCLUDE cortex_m.ld
