/* Memory of the firmware. The lengths are the budget the firmware must fit, so the link fails when
   it outgrows them: flash 128 KiB; RAM 192 KiB, the contiguous SRAM of an STM32F42x-class
   Cortex-M4F. The paper robot needs 15.1 KiB of RAM; the 7-joint arm and big13 need 43 and 56 KB
   (BENCHMARKS.md). The firmware stops when the stack overflows into the statics. QEMU's
   mps2-an386 maps 4 MiB of SSRAM at each origin. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 128K
  RAM   : ORIGIN = 0x20000000, LENGTH = 192K
}
