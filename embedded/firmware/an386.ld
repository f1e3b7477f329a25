/* MPS2 AN386 (Cortex-M4F) and AN500 (Cortex-M7): ZBT SSRAM1 for code at 0, SSRAM2/3 for
 * data at 0x20000000 (QEMU hw/arm/mps2.c). */
MEMORY
{
    FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 4M
    RAM (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
INCLUDE sections.ld
