/* Memory of the firmware. The lengths are the budget the firmware must fit, so the link fails when
   it outgrows them: flash 128 KiB; RAM 192 KiB, the contiguous SRAM of an STM32F42x-class
   Cortex-M4F, because building the controller peaks at about 100 KiB of stack on top of its
   40 KiB state (see BENCHMARKS.md; the firmware stops when the start-up overflows the stack).
   QEMU's mps2-an386 maps 4 MiB of SSRAM at each origin. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 128K
  RAM   : ORIGIN = 0x20000000, LENGTH = 192K
}
