/* STM32F205RG (RM0033 section 2.3): 1 MiB flash at 0x08000000, 128 KiB SRAM at 0x20000000. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1024K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}
__stack_size = 16K;
INCLUDE cortex_m.ld
