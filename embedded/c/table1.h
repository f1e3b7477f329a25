/* The closed loop of the paper's Table 1, written once in C against the geosmc C API and
 * shared by the firmware (embedded/firmware) and the host test (embedded/host).
 *
 * One step k, as geosmc.simulate runs it: the desired (q_d, w_d, w_d_dot) at t_k = k dt,
 * the controller's torque at the state (no noise: the ideal scenario), then the rigid body
 * advanced by RK4 over dt with the torque held and q renormalized, then the reference moved
 * to t_{k+1}. A sample k is (q_k, w_k, tau_k), taken between table1_command and
 * table1_advance.
 *
 * The run: true and model inertia M of eq:M, q(0) = (0, u) with u = (1, 2, 3)/sqrt(14),
 * w(0) = 0, q_d(0) = 1, w_d = (0, 0, 0.1) rad/s, dt = 1 ms; every controller of the
 * registry with its Table 1 (matched) gains.
 *
 * On wheels (storage for them given at init; the benchmark's rw_table1 scenario): the same body carries
 * geosmc.benchmark.WHEELS, a four-wheel pyramid with axes (+-1, +-1, 1)/sqrt(3), spin inertia
 * 1.2e-3 kg m^2, 0.05 N m and 6000 rpm per wheel, at rest at t = 0. A step then reads the
 * wheels' momentum h at the state, takes the law's torque with h (the commanded torque),
 * allocates it over the wheels (the motor torques u and the delivered body torque tau),
 * and advances body and wheels together under u. A sample adds the wheel speeds.
 *
 * With a MEKF (storage given at init; the rows "<name>+mekf"): the controller flies on the
 * estimate. Each step the gyro reads w + b with the constant bias b = (1e-3, -2e-3, 5e-4)
 * rad/s (no noise: the run is deterministic), the MEKF propagates over the last step with
 * it (k > 0), a star tracker (5" across, 40" about a +z boresight, its covariance from
 * geosmc_star_tracker_covariance_*) gives the true q every TABLE1_ST_PERIOD steps (k = 0
 * included), applied at once, and the law's torque is taken at (q_hat, w_hat). The filter
 * starts at q_hat = q(0), b_hat = 0, sigma 1e-3 rad and 1e-2 rad/s, for a gyro of angle
 * random walk 1e-5 rad/s^0.5 and rate random walk 1e-7 rad/s^1.5. A sample adds q_hat. */
#ifndef GEOSMC_TABLE1_H
#define GEOSMC_TABLE1_H

#include "geosmc.h"

#define TABLE1_DT 1e-3
#define TABLE1_STEPS 100000L
#define TABLE1_ST_PERIOD 100L

typedef struct {
    GeosmcControllerF32 controller;
    GeosmcRigidBodyF32 body;
    GeosmcReferenceF32 reference;
    GeosmcWheelsF32 *wheels; /* NULL: ideal torque */
    GeosmcMekfF32 *mekf;     /* NULL: the controller sees the true state */
    float q[4], omega[3], q_d[4], omega_d[3], omega_d_dot[3], tau[3], dt;
    float speeds[4], u[4], h[3], tau_c[3];
    float q_hat[4], omega_hat[3], omega_gyro[3], bias_hat[3], r[9];
    long k;
} Table1F32;

typedef struct {
    GeosmcControllerF64 controller;
    GeosmcRigidBodyF64 body;
    GeosmcReferenceF64 reference;
    GeosmcWheelsF64 *wheels; /* NULL: ideal torque */
    GeosmcMekfF64 *mekf;     /* NULL: the controller sees the true state */
    double q[4], omega[3], q_d[4], omega_d[3], omega_d_dot[3], tau[3], dt;
    double speeds[4], u[4], h[3], tau_c[3];
    double q_hat[4], omega_hat[3], omega_gyro[3], bias_hat[3], r[9];
    long k;
} Table1F64;

/* The run of controller `name` at step 0: with ideal torque if `wheels` is NULL, else on the
 * wheels, initialized in the storage `wheels` (the caller's); on the truth if `mekf` is NULL,
 * else on the estimate of a MEKF in the storage `mekf`; GEOSMC_STATUS_OK or why not. */
GeosmcStatus table1_init_f32(Table1F32 *run, const char *name, GeosmcWheelsF32 *wheels, GeosmcMekfF32 *mekf);
GeosmcStatus table1_init_f64(Table1F64 *run, const char *name, GeosmcWheelsF64 *wheels, GeosmcMekfF64 *mekf);
/* Whether the run of `name` is also measured on the MEKF's estimate (the paper's GSMC). */
int table1_on_mekf(const char *name);
/* Whether the run of `name` is also measured on wheels: the paper's GSMC and the law that
 * flies on Basilisk's wheels, MRPFeedback (the host test, the firmware and the Rust reference
 * all ask this list). */
int table1_on_wheels(const char *name);
/* The length of a run on wheels for a run of `steps` without: a tenth, at least 1,100 steps
 * (the firmware times steps 100 to 1,100) or all `steps` if fewer. The wheels' soft-float f64
 * step costs ~130,000 instructions on the M4F: full-length runs on wheels would add two
 * thirds to the firmware's time under QEMU. table1_reference.rs applies the same rule. */
long table1_steps_on_wheels(long steps);
/* The torque of step k (the state is unchanged). */
GeosmcStatus table1_command_f32(Table1F32 *run);
GeosmcStatus table1_command_f64(Table1F64 *run);
/* The plant and the reference advanced to step k + 1. */
GeosmcStatus table1_advance_f32(Table1F32 *run);
GeosmcStatus table1_advance_f64(Table1F64 *run);

/* A sample as one line, every number as the hex of its IEEE bits (exact), into `line`
 * (at least TABLE1_LINE bytes): "state <precision> <name> <k> q0..q3 w0..w2 tau0..tau2", and
 * on wheels "state <precision> <name>+rw <k> q0..q3 w0..w2 tau0..tau2 speed0..speed3", on the
 * MEKF "state <precision> <name>+mekf <k> q0..q3 w0..w2 tau0..tau2 q_hat0..q_hat3". */
#define TABLE1_LINE 384
void table1_format_f32(const Table1F32 *run, const char *name, char *line);
void table1_format_f64(const Table1F64 *run, const char *name, char *line);

/* Appends text or numbers to a NUL-terminated line (no printf on the firmware). */
char *table1_append(char *end, const char *text);
char *table1_append_uint(char *end, unsigned long long v);
char *table1_append_hex(char *end, unsigned long long v, int digits);

#endif
