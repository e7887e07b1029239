/* STM32F405 as QEMU's netduinoplus2 models it: 1 MB flash and 192 KB of SRAM in one block.
   The e-puck2's STM32F407 has the same flash and 192 KB of RAM too, but split: 128 KB SRAM at
   0x20000000 plus 64 KB core-coupled RAM (CCM) at 0x10000000, which QEMU does not model. See
   README.md ("On a real board") for the layout to use there. */
MEMORY
{
  FLASH : ORIGIN = 0x08000000, LENGTH = 1024K
  RAM   : ORIGIN = 0x20000000, LENGTH = 192K
}
