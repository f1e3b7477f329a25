/* The measuring firmware: for every controller of the registry, in single and double
 * precision, it runs the Table 1 loop (embedded/c/table1.c, the same C code as the host
 * test), and for the controllers table1_on_wheels names the same loop on four reaction
 * wheels (rows named "<name>+rw"); it prints, through semihosting, lines that
 * scripts/embedded_report.py reads:
 *
 *   calib <instructions> <ticks>          SysTick ticks around a loop of known length
 *   eval <precision> <name> <calls> <ticks>   geosmc_controller_torque_* calls at step 0
 *   step <precision> <name> <steps> <ticks>   closed-loop steps 100 .. 100 + steps
 *   initstack <precision> <name> 0 <bytes>    peak stack of the run's init (painted stack)
 *   stack <precision> <name> 0 <bytes>        peak stack of its calls after the init
 *   state <precision> <name> <k> ...          samples of the run, as the host prints them
 *   mekf <precision> <call> <calls> <ticks>   the MEKF's calls alone: "propagate" (one gyro
 *                                             step) and "update" (a star-tracker update)
 *
 * Rows named "<name>+mekf" fly the law on the estimate of a MEKF (table1.h): a step is the
 * gyro read, the MEKF's propagation, its estimate, the law and the plant, with a star-tracker
 * update every TABLE1_ST_PERIOD steps (ten of the thousand timed steps).
 *
 * Built with -DMIX it runs only MIX_CALLS evaluations and MIX_STEPS steps per controller and
 * precision, each group between two calls of mix_mark(), for an instruction trace
 * (qemu -singlestep -d exec,nochain) from which scripts/embedded_report.py takes the
 * instruction mix behind its cycle estimates.
 *
 * Built with -DF32_ONLY it leaves out double precision: the image a single-precision
 * flight computer would carry, every controller linked (its size is reported).
 *
 * Instructions are counted with QEMU's -icount shift=0: every instruction advances the
 * virtual clock by 1 ns, and SysTick counts the board's 25 MHz clock, so one tick is 40
 * instructions; the `calib` lines check that against loops of known length. */
#include <stdint.h>

#include "geosmc.h"
#include "semihost.h"
#include "table1.h"

#ifndef STEPS_F32
#define STEPS_F32 TABLE1_STEPS
#endif
#ifndef STEPS_F64
#define STEPS_F64 10000L
#endif
#define EVERY 2000L
#define EVALS 1000L
#define TIMED_FROM 100L
#define TIMED_STEPS 1000L

#define SYST_CSR (*(volatile uint32_t *)0xE000E010)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018)
#define PAINT 0xC0DEFACEu

extern uint32_t _stack_bottom, _stack_top;

static uint32_t now(void)
{
    return SYST_CVR;
}

/* Ticks from `start` to `end` of the 24-bit down-counter (spans below 2^24 ticks). */
static uint32_t ticks(uint32_t start, uint32_t end)
{
    return (start - end) & 0xFFFFFFu;
}

static void emit(const char *kind, const char *precision, const char *name, long n, uint32_t value)
{
    char line[128], *end = line;
    *end = 0;
    end = table1_append(end, kind);
    end = table1_append(end, " ");
    if (precision) {
        end = table1_append(end, precision);
        end = table1_append(end, " ");
        end = table1_append(end, name);
        end = table1_append(end, " ");
    }
    end = table1_append_uint(end, (unsigned long long)n);
    end = table1_append(end, " ");
    end = table1_append_uint(end, value);
    table1_append(end, "\n");
    semihost_write(line);
}

#ifndef MIX
/* Loops of known length: `n` iterations of 2 (subs, bne) or 4 instructions. */
__attribute__((noinline)) static void spin2(uint32_t n)
{
    __asm volatile("1: subs %0, %0, #1\n bne 1b\n" : "+r"(n) : : "cc");
}

__attribute__((noinline)) static void spin4(uint32_t n)
{
    __asm volatile("1: subs %0, %0, #1\n nop\n nop\n bne 1b\n" : "+r"(n) : : "cc");
}

static void calibrate(void)
{
    static const uint32_t n[3] = {100000, 200000, 400000};
    int i;
    for (i = 0; i < 3; i++) {
        uint32_t t0 = now();
        spin2(n[i]);
        uint32_t t1 = now();
        emit("calib", 0, 0, (long)(2 * n[i]), ticks(t0, t1));
        t0 = now();
        spin4(n[i]);
        t1 = now();
        emit("calib", 0, 0, (long)(4 * n[i]), ticks(t0, t1));
    }
}
#endif

/* Paints the free stack below the caller's frame; stack_peak() finds the deepest word
 * that was written since. */
__attribute__((noinline)) static void stack_paint(void)
{
#ifdef MIX
    /* The MIX build reports no stack, and painting 32 KiB was a fifth of its trace. */
    return;
#endif
    volatile uint32_t *p = &_stack_bottom;
    volatile uint32_t *limit = (volatile uint32_t *)__builtin_frame_address(0) - 16;
    while (p < limit)
        *p++ = PAINT;
}

static uint32_t stack_peak(void)
{
    const uint32_t *p = &_stack_bottom;
    while (p < &_stack_top && *p == PAINT)
        p++;
    return (uint32_t)((const char *)&_stack_top - (const char *)p);
}

/* A marker in the instruction trace (MIX builds). */
__attribute__((noinline)) void mix_mark(void)
{
    __asm volatile("" ::: "memory");
}

#ifdef MIX
#undef EVALS
#undef TIMED_STEPS
#undef STEPS_F32
#undef STEPS_F64
#undef TIMED_FROM
#define EVALS MIX_CALLS
#define TIMED_FROM 2L
#define TIMED_STEPS MIX_STEPS
#define STEPS_F32 (TIMED_FROM + TIMED_STEPS)
#define STEPS_F64 (TIMED_FROM + TIMED_STEPS)
#define MARK() mix_mark()
#else
#define MARK() ((void)0)
#endif

/* One precision: the evaluation count, the timed steps, the run's samples, the peak stack;
 * on wheels if `wheels` (storage for them, in the caller's frame, so that only the runs on
 * wheels count it in their stack) is not NULL. */
#define MEASURE(SUFFIX, TYPE, WHEELS, MEKF, REAL, PRECISION, STEPS)                           \
    __attribute__((noinline)) static int run_##SUFFIX(const char *name, const char *label,    \
                                                      WHEELS *wheels, MEKF *mekf, long steps) \
    {                                                                                         \
        TYPE run;                                                                             \
        char line[TABLE1_LINE];                                                               \
        uint32_t t0 = 0, t1;                                                                  \
        long i;                                                                               \
        stack_paint();                                                                        \
        if (table1_init_##SUFFIX(&run, name, wheels, mekf))                                   \
            return 1;                                                                         \
        emit("initstack", PRECISION, label, 0, stack_peak());                                 \
        stack_paint();                                                                        \
        if (table1_command_##SUFFIX(&run))                                                    \
            return 1;                                                                         \
        MARK();                                                                               \
        t0 = now();                                                                           \
        for (i = 0; i < EVALS; i++)                                                           \
            geosmc_controller_torque_##SUFFIX(&run.controller, run.q, run.omega, run.q_d,     \
                                              run.omega_d, run.omega_d_dot, 0, run.tau);      \
        t1 = now();                                                                           \
        MARK();                                                                               \
        emit("eval", PRECISION, label, EVALS, ticks(t0, t1));                                 \
        if (table1_init_##SUFFIX(&run, name, wheels, mekf))                                   \
            return 1;                                                                         \
        stack_paint();                                                                        \
        for (;;) {                                                                            \
            if (run.k == TIMED_FROM) {                                                        \
                MARK();                                                                       \
                t0 = now();                                                                   \
            }                                                                                 \
            if (run.k == TIMED_FROM + TIMED_STEPS) {                                          \
                t1 = now();                                                                   \
                MARK();                                                                       \
                emit("step", PRECISION, label, TIMED_STEPS, ticks(t0, t1));                   \
            }                                                                                 \
            if (table1_command_##SUFFIX(&run))                                                \
                return 1;                                                                     \
            if (run.k % EVERY == 0 || run.k == steps) {                                       \
                table1_format_##SUFFIX(&run, name, line);                                     \
                semihost_write(line);                                                         \
                semihost_write("\n");                                                         \
            }                                                                                 \
            if (run.k == steps)                                                               \
                break;                                                                        \
            if (table1_advance_##SUFFIX(&run))                                                \
                return 1;                                                                     \
        }                                                                                     \
        emit("stack", PRECISION, label, 0, stack_peak());                                     \
        return 0;                                                                             \
    }                                                                                         \
    __attribute__((noinline)) static int on_wheels_##SUFFIX(const char *name, const char *label) \
    {                                                                                         \
        WHEELS storage;                                                                       \
        return run_##SUFFIX(name, label, &storage, NULL, table1_steps_on_wheels(STEPS));      \
    }                                                                                         \
    __attribute__((noinline)) static int on_mekf_##SUFFIX(const char *name, const char *label) \
    {                                                                                         \
        MEKF storage;                                                                         \
        return run_##SUFFIX(name, label, NULL, &storage, table1_steps_on_wheels(STEPS));      \
    }                                                                                         \
    static int measure_##SUFFIX(const char *name, const char *label, int wheeled, int estimated) \
    {                                                                                         \
        if (estimated)                                                                        \
            return on_mekf_##SUFFIX(name, label);                                             \
        return wheeled ? on_wheels_##SUFFIX(name, label) : run_##SUFFIX(name, label, NULL, NULL, STEPS); \
    }                                                                                         \
    /* The MEKF's calls alone, from the state of a Table 1 run's filter: EVALS propagations \
     * at a rate of 0.1 rad/s, then EVALS / 10 star-tracker updates (each after a capture   \
     * and one propagation, so that it applies the delayed measurement). */                 \
    __attribute__((noinline, unused)) static int mekf_calls_##SUFFIX(void)                    \
    {                                                                                         \
        static const REAL q[4] = {1, 0, 0, 0}, z3[3] = {0, 0, 0}, b[3] = {0, 0, 1};           \
        static const REAL w[3] = {0.01, -0.02, 0.1};                                          \
        MEKF f;                                                                               \
        REAL r[9];                                                                            \
        uint32_t t0, total = 0;                                                               \
        long i;                                                                               \
        if (geosmc_star_tracker_covariance_##SUFFIX((REAL)2.4240684055476800e-05,             \
                                                    (REAL)1.9392547244381440e-04, b, r) ||   \
            geosmc_mekf_init_##SUFFIX(&f, q, z3, (REAL)1e-3, (REAL)1e-2, (REAL)1e-5,          \
                                      (REAL)1e-7, NULL))                                      \
            return 1;                                                                         \
        t0 = now();                                                                           \
        for (i = 0; i < EVALS; i++)                                                           \
            geosmc_mekf_propagate_##SUFFIX(&f, w, (REAL)TABLE1_DT);                           \
        emit("mekf", PRECISION, "propagate", EVALS, ticks(t0, now()));                        \
        for (i = 0; i < EVALS / 10; i++) {                                                    \
            REAL q_hat[4], bias[3];                                                           \
            geosmc_mekf_capture_##SUFFIX(&f);                                                 \
            geosmc_mekf_propagate_##SUFFIX(&f, w, (REAL)TABLE1_DT);                           \
            geosmc_mekf_estimate_##SUFFIX(&f, q_hat, bias, NULL);                             \
            t0 = now();                                                                       \
            if (geosmc_mekf_update_##SUFFIX(&f, q_hat, r, NULL))                              \
                return 1;                                                                     \
            total += ticks(t0, now());                                                        \
        }                                                                                     \
        emit("mekf", PRECISION, "update", EVALS / 10, total);                                 \
        return 0;                                                                             \
    }

MEASURE(f32, Table1F32, GeosmcWheelsF32, GeosmcMekfF32, float, "f32", STEPS_F32)
#ifndef F32_ONLY
MEASURE(f64, Table1F64, GeosmcWheelsF64, GeosmcMekfF64, double, "f64", STEPS_F64)
#else
/* The single-precision flight image: built only for its size (scripts/embedded.sh). */
static int measure_f64(const char *name, const char *label, int wheeled, int estimated)
{
    (void)name, (void)label, (void)wheeled, (void)estimated;
    return 0;
}
__attribute__((unused)) static int mekf_calls_f64(void)
{
    return 0;
}
#endif

int main(void)
{
    size_t i, n = geosmc_controller_count();
    char name[32], label[40];
    int wheeled, estimated;
    SYST_RVR = 0xFFFFFFu;
    SYST_CVR = 0;
    SYST_CSR = 5; /* enabled, processor clock, no interrupt */
#ifndef MIX
    calibrate();
#endif
    for (i = 0; i < n; i++) {
        if (geosmc_controller_name(i, name, sizeof name) != GEOSMC_STATUS_OK)
            return 1;
        for (wheeled = 0; wheeled <= table1_on_wheels(name); wheeled++) {
            table1_append(table1_append(label, name), wheeled ? "+rw" : "");
            if (measure_f32(name, label, wheeled, 0) || measure_f64(name, label, wheeled, 0)) {
                semihost_write("error: a Table 1 run failed\n");
                return 1;
            }
        }
        for (estimated = 1; estimated <= table1_on_mekf(name); estimated++) {
            table1_append(table1_append(label, name), "+mekf");
            if (measure_f32(name, label, 0, 1) || measure_f64(name, label, 0, 1)) {
                semihost_write("error: a Table 1 run on the MEKF failed\n");
                return 1;
            }
        }
    }
#ifndef MIX
    if (mekf_calls_f32() || mekf_calls_f64()) {
        semihost_write("error: the MEKF's calls failed\n");
        return 1;
    }
#endif
    semihost_write("done\n");
    return 0;
}
