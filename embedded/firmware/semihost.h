/* ARM semihosting (QEMU -semihosting-config enable=on): the firmware's only I/O. */
#ifndef SEMIHOST_H
#define SEMIHOST_H

/* SYS_WRITE0: a NUL-terminated string to QEMU's standard output. */
static inline void semihost_write(const char *text)
{
    register int r0 __asm("r0") = 0x04;
    register const char *r1 __asm("r1") = text;
    __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
}

/* SYS_EXIT: ends QEMU with exit status 0 (`ok`) or 1. */
static inline void semihost_exit(int ok)
{
    register int r0 __asm("r0") = 0x18;
    register int r1 __asm("r1") = ok ? 0x20026 : 0x20023;
    __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    for (;;) {
    }
}

#endif
