/* Start-up for the MPS2 boards QEMU emulates (Cortex-M4F AN386, Cortex-M7 AN500,
 * Cortex-M33 AN505): the vector table, the FPU switched on before any C code runs, .data
 * copied and .bss zeroed, then main(); its result ends QEMU through semihosting. */
#include <stdint.h>

#include "semihost.h"

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _stack_top;
int main(void);

void reset_c(void);
void reset_handler(void);
void fault_handler(void);

/* CPACR: full access to CP10 and CP11 (the FPU), then the C start-up. Written in assembly
 * so that no FPU instruction can run before it. */
__attribute__((naked)) void reset_handler(void)
{
    __asm volatile(
        "ldr r0, =0xE000ED88\n"
        "ldr r1, [r0]\n"
        "orr r1, r1, #(0xF << 20)\n"
        "str r1, [r0]\n"
        "dsb\n"
        "isb\n"
        "b reset_c\n");
}

void reset_c(void)
{
    uint32_t *src = &_sidata, *dst = &_sdata;
    while (dst < &_edata)
        *dst++ = *src++;
    for (dst = &_sbss; dst < &_ebss;)
        *dst++ = 0;
    semihost_exit(main() == 0);
}

void fault_handler(void)
{
    semihost_write("fault: the firmware took an exception\n");
    semihost_exit(0);
}

__attribute__((section(".vectors"), used)) const void *const vectors[16] = {
    &_stack_top,   reset_handler, fault_handler, fault_handler, fault_handler, fault_handler,
    fault_handler, fault_handler, 0,             0,             0,             0,
    fault_handler, fault_handler, fault_handler, fault_handler,
};
