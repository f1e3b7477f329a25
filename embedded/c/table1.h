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
 * registry with its Table 1 (matched) gains. */
#ifndef GEOSMC_TABLE1_H
#define GEOSMC_TABLE1_H

#include "geosmc.h"

#define TABLE1_DT 1e-3
#define TABLE1_STEPS 100000L

typedef struct {
    GeosmcControllerF32 controller;
    GeosmcRigidBodyF32 body;
    GeosmcReferenceF32 reference;
    float q[4], omega[3], q_d[4], omega_d[3], omega_d_dot[3], tau[3], dt;
    long k;
} Table1F32;

typedef struct {
    GeosmcControllerF64 controller;
    GeosmcRigidBodyF64 body;
    GeosmcReferenceF64 reference;
    double q[4], omega[3], q_d[4], omega_d[3], omega_d_dot[3], tau[3], dt;
    long k;
} Table1F64;

/* The run of controller `name` at step 0; GEOSMC_STATUS_OK or why not. */
GeosmcStatus table1_init_f32(Table1F32 *run, const char *name);
GeosmcStatus table1_init_f64(Table1F64 *run, const char *name);
/* The torque of step k (the state is unchanged). */
GeosmcStatus table1_command_f32(Table1F32 *run);
GeosmcStatus table1_command_f64(Table1F64 *run);
/* The plant and the reference advanced to step k + 1. */
GeosmcStatus table1_advance_f32(Table1F32 *run);
GeosmcStatus table1_advance_f64(Table1F64 *run);

/* A sample as one line, every number as the hex of its IEEE bits (exact), into `line`
 * (at least 256 bytes): "state <precision> <name> <k> q0..q3 w0..w2 tau0..tau2". */
void table1_format_f32(const Table1F32 *run, const char *name, char *line);
void table1_format_f64(const Table1F64 *run, const char *name, char *line);

/* Appends text or numbers to a NUL-terminated line (no printf on the firmware). */
char *table1_append(char *end, const char *text);
char *table1_append_uint(char *end, unsigned long long v);
char *table1_append_hex(char *end, unsigned long long v, int digits);

#endif
