/* MPS2 AN505 (Cortex-M33, booting secure): the secure aliases of ZBT SSRAM1 for code at
 * 0x10000000 (the initial secure VTOR) and of SSRAM2 for data at 0x38000000
 * (QEMU hw/arm/mps2-tz.c). */
MEMORY
{
    FLASH (rx) : ORIGIN = 0x10000000, LENGTH = 4M
    RAM (rwx) : ORIGIN = 0x38000000, LENGTH = 2M
}
INCLUDE sections.ld
