/* QEMU mps2-an386 (ARM AN386: Cortex-M4F on MPS2): code in SSRAM1 at 0x0,
 * data in SSRAM2/3 at 0x20000000. The lengths are what this example uses,
 * not the board's 4 MiB each: the flash budget is 64 KiB, checked
 * by scripts/test-ffi.sh from the ELF's section sizes. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 1M
  RAM   : ORIGIN = 0x20000000, LENGTH = 256K
}
