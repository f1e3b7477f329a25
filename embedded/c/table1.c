/* The Table 1 loop for both precisions (see table1.h). */
#include "table1.h"

char *table1_append(char *end, const char *text)
{
    while (*text)
        *end++ = *text++;
    *end = 0;
    return end;
}

char *table1_append_uint(char *end, unsigned long long v)
{
    char digits[24];
    int n = 0;
    do {
        digits[n++] = (char)('0' + (int)(v % 10));
        v /= 10;
    } while (v);
    while (n)
        *end++ = digits[--n];
    *end = 0;
    return end;
}

char *table1_append_hex(char *end, unsigned long long v, int digits)
{
    static const char hex[] = "0123456789abcdef";
    int i;
    for (i = digits - 1; i >= 0; i--)
        *end++ = hex[(v >> (4 * i)) & 0xf];
    *end = 0;
    return end;
}

static int same(const char *a, const char *b)
{
    while (*a && *a == *b)
        a++, b++;
    return *a == 0 && *b == 0;
}

int table1_on_wheels(const char *name)
{
    return same(name, "gsmc") || same(name, "mrp_feedback");
}

int table1_on_mekf(const char *name)
{
    return same(name, "gsmc");
}

long table1_steps_on_wheels(long steps)
{
    long w = steps / 10;
    if (w < 1100)
        w = steps < 1100 ? steps : 1100;
    return w;
}

#define REAL float
#define BITS uint32_t
#define SUFFIX f32
#define PRECISION_TYPE F32
#define PRECISION_NAME "f32"
#include "table1_impl.h"
#undef REAL
#undef BITS
#undef SUFFIX
#undef PRECISION_TYPE
#undef PRECISION_NAME

#define REAL double
#define BITS uint64_t
#define SUFFIX f64
#define PRECISION_TYPE F64
#define PRECISION_NAME "f64"
#include "table1_impl.h"
