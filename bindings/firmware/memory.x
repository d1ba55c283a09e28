/* QEMU mps2-an386 (AN386, Cortex-M4): 4 MiB of SSRAM1 at 0 holds the code,
   as flash would on a board; SSRAM2/3 at 0x20000000 is the RAM. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   : ORIGIN = 0x20000000, LENGTH = 4M
}
