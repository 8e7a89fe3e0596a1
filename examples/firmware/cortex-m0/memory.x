/* nRF51822 (BBC micro:bit v1): 256 KB flash, 16 KB RAM. Change for your chip. */
MEMORY
{
  FLASH : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   : ORIGIN = 0x20000000, LENGTH = 16K
}
