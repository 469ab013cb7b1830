/* Memory of the firmware. The lengths are the budget the firmware must fit (flash 128 KiB; RAM
   128 KiB, of which the controller needs about 40 KiB: see BENCHMARKS.md), so the link fails when it
   outgrows them. QEMU's mps2-an386 maps 4 MiB of SSRAM at each origin. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 128K
  RAM   : ORIGIN = 0x20000000, LENGTH = 128K
}
