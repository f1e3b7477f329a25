/* The host test of the C API (gcc, linked with the host build of libgeosmc_c.a).
 *
 *   test_capi <steps_f32> <steps_f64> <every>
 *       prints the Table 1 samples (every `every` steps and the last) of every controller,
 *       in single then double precision (embedded/c/table1.c), then checks the API's
 *       refusals; exits 1 if a check fails.
 *
 * scripts/embedded.sh compares the samples with the Rust core's closed_loop::run
 * (embedded/check/src/bin/table1_reference.rs): they must agree bit for bit. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "geosmc.h"
#include "table1.h"

static int failures = 0;

#define CHECK(cond)                                                        \
    do {                                                                   \
        if (!(cond)) {                                                     \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
            failures++;                                                    \
        }                                                                  \
    } while (0)

/* The Table 1 run of `name` in one precision, its samples printed (embedded/c/table1.h). */
#define RUN(SUFFIX, TYPE, WHEELS, MEKF)                                      \
    static int run_##SUFFIX(const char *name, int wheeled, int estimated, long steps, long every) \
    {                                                                        \
        TYPE run;                                                            \
        WHEELS storage;                                                      \
        MEKF filter;                                                         \
        char line[TABLE1_LINE];                                              \
        if (table1_init_##SUFFIX(&run, name, wheeled ? &storage : NULL, estimated ? &filter : NULL)) \
            return 1;                                                        \
        for (;;) {                                                           \
            if (table1_command_##SUFFIX(&run) != GEOSMC_STATUS_OK)           \
                return 1;                                                    \
            if (run.k % every == 0 || run.k == steps) {                      \
                table1_format_##SUFFIX(&run, name, line);                    \
                puts(line);                                                  \
            }                                                                \
            if (run.k == steps)                                              \
                return 0;                                                    \
            if (table1_advance_##SUFFIX(&run) != GEOSMC_STATUS_OK)           \
                return 1;                                                    \
        }                                                                    \
    }

RUN(f32, Table1F32, GeosmcWheelsF32, GeosmcMekfF32)
RUN(f64, Table1F64, GeosmcWheelsF64, GeosmcMekfF64)

/* The MEKF: refusals by name, a propagation at rest, the delayed update, the estimate. */
static void check_mekf(void)
{
    const double q[4] = {1, 0, 0, 0}, zero4[4] = {0, 0, 0, 0}, z3[3] = {0, 0, 0}, b[3] = {0, 0, 1};
    const double w[3] = {0.01, -0.02, 0.1};
    double r[9], qq[4], bb[3], sigma[6], ww[3], nis = -1, bad_r[9];
    GeosmcMekfF64 f;
    GeosmcMekfF32 f32;
    GeosmcError err;
    int i;

    memset(&f, 0, sizeof f);
    CHECK(geosmc_mekf_propagate_f64(&f, w, 1e-3) == GEOSMC_STATUS_NOT_INITIALIZED);
    CHECK(geosmc_mekf_init_f64(&f, zero4, z3, 1e-3, 1e-4, 1e-5, 1e-7, &err) == GEOSMC_STATUS_ZERO_QUATERNION);
    CHECK(strcmp(err.param, "q0") == 0);
    CHECK(geosmc_mekf_init_f64(&f, q, z3, -1e-3, 1e-4, 1e-5, 1e-7, &err) == GEOSMC_STATUS_NEGATIVE);
    CHECK(strcmp(err.param, "attitude_sigma") == 0);
    CHECK(geosmc_mekf_init_f64(&f, q, NULL, 1e-3, 1e-4, 1e-5, 1e-7, &err) == GEOSMC_STATUS_NULL_POINTER);
    CHECK(strcmp(err.param, "bias0") == 0);
    CHECK(geosmc_mekf_init_f64(&f, q, z3, 1e-3, 1e-4, 1e-5, NAN, &err) == GEOSMC_STATUS_NOT_FINITE);
    CHECK(strcmp(err.param, "rate_random_walk") == 0);
    CHECK(geosmc_mekf_init_f64(&f, q, z3, 1e-3, 1e-4, 1e-5, 1e-7, &err) == GEOSMC_STATUS_OK);
    CHECK(geosmc_mekf_init_f32(&f32, NULL, NULL, 0, 0, 0, 0, &err) == GEOSMC_STATUS_NULL_POINTER);

    /* The star tracker's covariance: 1 and 9 on a +z boresight. */
    CHECK(geosmc_star_tracker_covariance_f64(1.0, 3.0, b, r) == GEOSMC_STATUS_OK);
    CHECK(r[0] == 1 && r[4] == 1 && r[8] == 9 && r[1] == 0 && r[2] == 0);
    CHECK(geosmc_star_tracker_covariance_f64(1.0, 3.0, z3, r) == GEOSMC_STATUS_ZERO_VECTOR);
    CHECK(geosmc_star_tracker_covariance_f64(-1.0, 3.0, b, r) == GEOSMC_STATUS_NEGATIVE);
    CHECK(geosmc_star_tracker_covariance_f64(2.4e-5, 1.9e-4, b, r) == GEOSMC_STATUS_OK);

    /* Propagation: refusals leave the filter alone; at rest the attitude sigma grows. */
    CHECK(geosmc_mekf_propagate_f64(&f, w, 0.0) == GEOSMC_STATUS_NOT_POSITIVE);
    ww[0] = NAN, ww[1] = 0, ww[2] = 0;
    CHECK(geosmc_mekf_propagate_f64(&f, ww, 1e-3) == GEOSMC_STATUS_NOT_FINITE);
    CHECK(geosmc_mekf_estimate_f64(&f, qq, bb, sigma) == GEOSMC_STATUS_OK);
    CHECK(sigma[0] == 1e-3 && sigma[3] == 1e-4 && qq[0] == 1);
    for (i = 0; i < 100; i++)
        CHECK(geosmc_mekf_propagate_f64(&f, w, 1e-3) == GEOSMC_STATUS_OK);
    CHECK(geosmc_mekf_estimate_f64(&f, qq, bb, sigma) == GEOSMC_STATUS_OK);
    CHECK(sigma[0] > 1e-3 && qq[3] > 0 && fabs(qq[3] - sin(0.005)) < 1e-3);

    /* A measurement taken at the capture and applied 5 steps later: the filter's sigma
       falls to the star tracker's, and the NIS is written. */
    CHECK(geosmc_mekf_capture_f64(&f) == GEOSMC_STATUS_OK);
    for (i = 0; i < 5; i++)
        CHECK(geosmc_mekf_propagate_f64(&f, w, 1e-3) == GEOSMC_STATUS_OK);
    memcpy(bad_r, r, sizeof bad_r);
    bad_r[1] = 1e-9; /* not symmetric */
    CHECK(geosmc_mekf_update_f64(&f, qq, bad_r, &nis) == GEOSMC_STATUS_NOT_SYMMETRIC && nis == -1);
    for (i = 0; i < 9; i++)
        bad_r[i] = -r[i];
    CHECK(geosmc_mekf_update_f64(&f, qq, bad_r, &nis) == GEOSMC_STATUS_NOT_POSITIVE_DEFINITE && nis == -1);
    CHECK(geosmc_mekf_update_f64(&f, zero4, r, &nis) == GEOSMC_STATUS_ZERO_QUATERNION);
    CHECK(geosmc_mekf_update_f64(&f, qq, r, &nis) == GEOSMC_STATUS_OK && nis >= 0);
    CHECK(geosmc_mekf_estimate_f64(&f, qq, bb, sigma) == GEOSMC_STATUS_OK);
    CHECK(sigma[0] < 3e-5 && sigma[0] > 1e-5);
    CHECK(geosmc_mekf_estimate_f64(&f, qq, bb, NULL) == GEOSMC_STATUS_OK);
    CHECK(geosmc_mekf_rate_f64(&f, w, ww) == GEOSMC_STATUS_OK);
    CHECK(ww[0] == w[0] - bb[0] && ww[2] == w[2] - bb[2]);
    CHECK(geosmc_mekf_capture_f64(NULL) == GEOSMC_STATUS_NULL_POINTER);
}

/* The wheels: refusals by name, the allocation's limits, a failure, the law's wheel term. */
static void check_wheels(void)
{
    static const double m[9] = {3.6046, -0.0706, 0.1491, -0.0706, 8.6868, 0.0449, 0.1491, 0.0449, 9.3484};
    static const double axes[12] = {1, 1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1};
    static const double j_s[4] = {1.2e-3, 1.2e-3, 1.2e-3, 1.2e-3}, u_max[4] = {0.05, 0.05, 0.05, 0.05};
    static const double w_max[4] = {600, 600, 600, 600}, flat[12] = {0};
    const double q[4] = {0.5, 0.5, 0.5, 0.5}, w[3] = {0.1, 0.2, 0.3}, z3[3] = {0, 0, 0}, one[4] = {1, 0, 0, 0};
    double speeds[4] = {10, -20, 30, 600}, u[4] = {7, 7, 7, 7}, tau[3] = {7, 7, 7}, h[3], big[3] = {-1, 1, -1};
    double qq[4], ww[3], ss[4], plain[3], wheeled[3];
    GeosmcWheelsF64 wh;
    GeosmcControllerF64 c;
    GeosmcError err;
    int i;

    memset(&wh, 0, sizeof wh);
    CHECK(geosmc_wheels_allocate_f64(&wh, big, speeds, 0, u, tau) == GEOSMC_STATUS_NOT_INITIALIZED);
    CHECK(geosmc_wheels_init_f64(&wh, m, 5, axes, j_s, u_max, w_max, NULL, NULL, &err) == GEOSMC_STATUS_TOO_MANY);
    CHECK(strcmp(err.param, "count") == 0);
    CHECK(geosmc_wheels_init_f64(&wh, m, 4, flat, j_s, u_max, w_max, NULL, NULL, &err) == GEOSMC_STATUS_ZERO_VECTOR);
    CHECK(strcmp(err.param, "axes") == 0);
    CHECK(geosmc_wheels_init_f64(&wh, m, 4, axes, j_s, z3, w_max, NULL, NULL, &err) == GEOSMC_STATUS_NOT_POSITIVE);
    CHECK(strcmp(err.param, "max_torque") == 0);
    CHECK(geosmc_wheels_init_f64(&wh, m, 4, axes, NULL, u_max, w_max, NULL, NULL, &err) == GEOSMC_STATUS_NULL_POINTER);
    CHECK(strcmp(err.param, "spin_inertia") == 0);
    CHECK(geosmc_wheels_init_f64(&wh, m, 4, axes, j_s, u_max, w_max, j_s, NULL, &err) == GEOSMC_STATUS_NULL_POINTER);
    CHECK(strcmp(err.param, "viscous") == 0);
    CHECK(geosmc_wheels_init_f64(&wh, m, 4, axes, j_s, u_max, w_max, NULL, NULL, &err) == GEOSMC_STATUS_OK);

    /* A large command (GG^T = 4/3 I: u = -3/4 G^T tau = +-0.25 N m each): wheels 0-2 at their
       0.05 N m limit, and none for wheel 3, which it would spin faster than its 600 rad/s. */
    CHECK(geosmc_wheels_allocate_f64(&wh, big, speeds, 0, u, tau) == GEOSMC_STATUS_OK);
    for (i = 0; i < 3; i++)
        CHECK(fabs(u[i]) == 0.05);
    CHECK(u[3] == 0.0);
    /* Refusals leave the outputs alone. */
    memcpy(ww, u, sizeof ww);
    big[0] = NAN;
    CHECK(geosmc_wheels_allocate_f64(&wh, big, speeds, 0, u, tau) == GEOSMC_STATUS_NOT_FINITE);
    CHECK(memcmp(ww, u, sizeof ww) == 0);
    CHECK(geosmc_wheels_fail_f64(&wh, 4, 0, GEOSMC_FAULT_STUCK) == GEOSMC_STATUS_NO_SUCH_WHEEL);
    CHECK(geosmc_wheels_fail_f64(&wh, 0, 0, 9) == GEOSMC_STATUS_NOT_ONE_OF);
    /* Wheel 0 unpowered from step 5: no torque from it then. */
    CHECK(geosmc_wheels_fail_f64(&wh, 0, 5, GEOSMC_FAULT_UNPOWERED) == GEOSMC_STATUS_OK);
    big[0] = 0.01, big[1] = 0.0, big[2] = 0.0;
    CHECK(geosmc_wheels_allocate_f64(&wh, big, speeds, 4, u, tau) == GEOSMC_STATUS_OK && u[0] != 0);
    CHECK(geosmc_wheels_allocate_f64(&wh, big, speeds, 5, u, tau) == GEOSMC_STATUS_OK && u[0] == 0);
    CHECK(fabs(tau[0] - 0.01) < 1e-15 && fabs(tau[1]) < 1e-15 && fabs(tau[2]) < 1e-15);

    /* The law's wheel term: omega x h added to the torque without wheels. */
    CHECK(geosmc_wheels_momentum_f64(&wh, w, speeds, h) == GEOSMC_STATUS_OK);
    CHECK(geosmc_table1_init_f64(&c, "gsmc", m, &err) == GEOSMC_STATUS_OK);
    CHECK(geosmc_controller_torque_f64(&c, q, w, one, z3, z3, 0, plain) == GEOSMC_STATUS_OK);
    CHECK(geosmc_controller_reset_f64(&c) == GEOSMC_STATUS_OK);
    CHECK(geosmc_controller_torque_wheels_f64(&c, q, w, h, one, z3, z3, 0, wheeled) == GEOSMC_STATUS_OK);
    CHECK(fabs(wheeled[0] - plain[0] - (w[1] * h[2] - w[2] * h[1])) < 1e-15);
    CHECK(fabs(wheeled[1] - plain[1] - (w[2] * h[0] - w[0] * h[2])) < 1e-15);
    CHECK(fabs(wheeled[2] - plain[2] - (w[0] * h[1] - w[1] * h[0])) < 1e-15);
    CHECK(geosmc_controller_torque_wheels_f64(&c, q, w, NULL, one, z3, z3, 0, wheeled) == GEOSMC_STATUS_NULL_POINTER);

    /* A step in place; a stuck wheel stops at its step. */
    memcpy(qq, q, sizeof qq);
    memcpy(ww, w, sizeof ww);
    memcpy(ss, speeds, sizeof ss);
    CHECK(geosmc_wheels_step_f64(&wh, qq, ww, ss, u, z3, 0.0, 0, qq, ww, ss) == GEOSMC_STATUS_NOT_POSITIVE);
    CHECK(geosmc_wheels_step_f64(&wh, qq, ww, ss, u, z3, 1e-3, 0, qq, ww, ss) == GEOSMC_STATUS_OK);
    CHECK(qq[0] != q[0] && ss[1] != speeds[1]);
    CHECK(geosmc_wheels_fail_f64(&wh, 2, 1, GEOSMC_FAULT_STUCK) == GEOSMC_STATUS_OK);
    CHECK(geosmc_wheels_step_f64(&wh, qq, ww, ss, u, z3, 1e-3, 1, qq, ww, ss) == GEOSMC_STATUS_OK);
    CHECK(ss[2] == 0.0);
}

/* Every refusal names its argument and never touches the outputs. */
static void check_refusals(void)
{
    static const double m[9] = {3.6046, -0.0706, 0.1491, -0.0706, 8.6868, 0.0449, 0.1491, 0.0449, 9.3484};
    static const double eye4[16] = {3, 0, 0, 0, 0, 3, 0, 0, 0, 0, 3, 0, 0, 0, 0, 3};
    static const double zero16[16] = {0};
    static const double kd[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const double q[4] = {0.5, 0.5, 0.5, 0.5}, w[3] = {0.1, 0.2, 0.3}, z3[3] = {0, 0, 0};
    const double one[4] = {1, 0, 0, 0}, zero4[4] = {0, 0, 0, 0};
    double bad_m[9], tau[3] = {7, 7, 7}, qq[4], ww[3];
    GeosmcControllerF64 c, by_gains;
    GeosmcControllerF32 c32;
    GeosmcRigidBodyF64 body;
    GeosmcError err;
    char name[32];
    size_t i;

    /* The registry, by index. */
    CHECK(geosmc_controller_count() >= 6); /* the samples cover every one (scripts/embedded.sh) */
    CHECK(geosmc_controller_name(0, name, sizeof name) == GEOSMC_STATUS_OK && strcmp(name, "gsmc") == 0);
    CHECK(geosmc_controller_name(99, name, sizeof name) == GEOSMC_STATUS_UNKNOWN);
    CHECK(geosmc_controller_name(1, name, 3) == GEOSMC_STATUS_ZERO);
    CHECK(geosmc_controller_name(0, NULL, 8) == GEOSMC_STATUS_NULL_POINTER);

    /* Not initialized, NULL handles. */
    memset(&c, 0, sizeof c);
    CHECK(geosmc_controller_torque_f64(&c, q, w, one, z3, z3, 0, tau) == GEOSMC_STATUS_NOT_INITIALIZED);
    CHECK(geosmc_controller_torque_f64(NULL, q, w, one, z3, z3, 0, tau) == GEOSMC_STATUS_NULL_POINTER);
    CHECK(geosmc_controller_reset_f64(&c) == GEOSMC_STATUS_NOT_INITIALIZED);
    CHECK(tau[0] == 7 && tau[1] == 7 && tau[2] == 7);

    /* Constructors: the status, the argument's name and the core's message. */
    CHECK(geosmc_gsmc_init_f64(&c, m, 6.0, -0.1, eye4, GEOSMC_SIGN_MODE_NONE, 0.1, &err) == GEOSMC_STATUS_NOT_POSITIVE);
    CHECK(err.status == GEOSMC_STATUS_NOT_POSITIVE && strcmp(err.param, "lam") == 0);
    CHECK(strcmp(err.message, "lam: must be positive, got -0.1") == 0);
    CHECK(geosmc_gsmc_init_f64(&c, m, 20.0, 0.1, eye4, GEOSMC_SIGN_MODE_NONE, 0.1, &err) == GEOSMC_STATUS_M0_OUT_OF_RANGE);
    CHECK(strcmp(err.param, "m0") == 0);
    CHECK(geosmc_gsmc_init_f64(&c, m, 6.0, 0.1, eye4, 7, 0.1, &err) == GEOSMC_STATUS_NOT_ONE_OF);
    CHECK(strcmp(err.param, "sign_mode") == 0);
    CHECK(geosmc_gsmc_init_f64(&c, m, 6.0, 0.1, eye4, GEOSMC_SIGN_MODE_HYSTERESIS, 1.5, &err) == GEOSMC_STATUS_NOT_IN_OPEN_UNIT_INTERVAL);
    CHECK(strcmp(err.param, "hysteresis") == 0);
    CHECK(geosmc_gsmc_init_f64(&c, m, 6.0, 0.1, NULL, GEOSMC_SIGN_MODE_NONE, 0.1, &err) == GEOSMC_STATUS_NULL_POINTER);
    CHECK(strcmp(err.param, "k_r") == 0);
    CHECK(geosmc_gsmc_init_f64(NULL, m, 6.0, 0.1, eye4, GEOSMC_SIGN_MODE_NONE, 0.1, NULL) == GEOSMC_STATUS_NULL_POINTER);
    memcpy(bad_m, m, sizeof bad_m);
    bad_m[1] = 0.5; /* not symmetric */
    CHECK(geosmc_quaternion_pd_init_f64(&c, bad_m, 1.0, kd, &err) == GEOSMC_STATUS_NOT_SYMMETRIC);
    CHECK(strcmp(err.param, "inertia") == 0);
    for (i = 0; i < 9; i++)
        bad_m[i] = 0;
    bad_m[0] = 1, bad_m[4] = 1, bad_m[8] = 3; /* breaks the triangle inequality */
    CHECK(geosmc_quaternion_pd_init_f64(&c, bad_m, 1.0, kd, &err) == GEOSMC_STATUS_NOT_A_RIGID_BODY);
    bad_m[8] = NAN;
    CHECK(geosmc_geometric_so3_init_f64(&c, bad_m, 1.0, kd, &err) == GEOSMC_STATUS_NOT_FINITE);
    CHECK(geosmc_hybrid_quaternion_init_f64(&c, m, 1.0, kd, 0.0, &err) == GEOSMC_STATUS_NOT_IN_OPEN_UNIT_INTERVAL);
    /* Ki = 0 is no integral action and INFINITY no limit (Basilisk's meanings); a negative
       Ki, or a limit without integral action, is refused by name. */
    CHECK(geosmc_mrp_feedback_init_f64(&c, m, 1.0, kd, 0.0, INFINITY, 0, NULL, &err) == GEOSMC_STATUS_OK);
    CHECK(geosmc_mrp_feedback_init_f64(&c, m, 1.0, kd, 0.01, 0.0, 1, NULL, &err) == GEOSMC_STATUS_OK);
    CHECK(geosmc_mrp_feedback_init_f64(&c, m, 1.0, kd, -0.01, INFINITY, 0, NULL, &err) == GEOSMC_STATUS_NEGATIVE);
    CHECK(strcmp(err.param, "Ki") == 0);
    CHECK(geosmc_mrp_feedback_init_f64(&c, m, 1.0, kd, 0.0, 0.5, 0, NULL, &err) == GEOSMC_STATUS_ONLY_WITH);
    CHECK(strcmp(err.param, "integral_limit") == 0);
    CHECK(geosmc_mrp_feedback_init_f64(&c, m, 1.0, kd, 0.0, INFINITY, 2, NULL, &err) == GEOSMC_STATUS_NOT_ONE_OF);
    CHECK(strcmp(err.param, "gyroscopic") == 0);
    CHECK(geosmc_euclidean_smc_init_f64(&c, m, 6.0, eye4, zero16, &err) == GEOSMC_STATUS_NOT_POSITIVE_DEFINITE);
    CHECK(strcmp(err.param, "k_s") == 0);
    CHECK(geosmc_table1_init_f64(&c, "pid", m, &err) == GEOSMC_STATUS_UNKNOWN && strcmp(err.param, "name") == 0);
    CHECK(geosmc_table1_init_f32(&c32, NULL, NULL, &err) == GEOSMC_STATUS_NULL_POINTER);
    CHECK(strcmp(geosmc_status_message(GEOSMC_STATUS_ZERO_QUATERNION), "must be a nonzero quaternion") == 0);
    CHECK(strcmp(geosmc_status_message(12345), "not a geosmc status") == 0);

    /* Torque: refused inputs leave tau alone. */
    CHECK(geosmc_table1_init_f64(&c, "gsmc", m, &err) == GEOSMC_STATUS_OK && err.status == GEOSMC_STATUS_OK);
    CHECK(err.param[0] == 0 && err.message[0] == 0);
    CHECK(geosmc_controller_torque_f64(&c, zero4, w, one, z3, z3, 0, tau) == GEOSMC_STATUS_ZERO_QUATERNION);
    CHECK(geosmc_controller_torque_f64(&c, q, w, zero4, z3, z3, 0, tau) == GEOSMC_STATUS_ZERO_QUATERNION);
    ww[0] = INFINITY, ww[1] = 0, ww[2] = 0;
    CHECK(geosmc_controller_torque_f64(&c, q, ww, one, z3, z3, 0, tau) == GEOSMC_STATUS_NOT_FINITE);
    CHECK(geosmc_controller_torque_f64(&c, q, w, one, z3, z3, NAN, tau) == GEOSMC_STATUS_NOT_FINITE);
    CHECK(geosmc_controller_torque_f64(&c, q, w, one, z3, z3, 0, NULL) == GEOSMC_STATUS_NULL_POINTER);
    CHECK(tau[0] == 7 && tau[1] == 7 && tau[2] == 7);

    /* The same law from its gains and from its name gives the same torque, bit for bit. */
    CHECK(geosmc_gsmc_init_f64(&by_gains, m, 6.0, 0.1, eye4, GEOSMC_SIGN_MODE_NONE, 0.1, &err) == GEOSMC_STATUS_OK);
    {
        double a[3], b[3];
        CHECK(geosmc_controller_torque_f64(&c, q, w, one, z3, z3, 0, a) == GEOSMC_STATUS_OK);
        CHECK(geosmc_controller_torque_f64(&by_gains, q, w, one, z3, z3, 0, b) == GEOSMC_STATUS_OK);
        CHECK(memcmp(a, b, sizeof a) == 0);
        CHECK(geosmc_controller_reset_f64(&c) == GEOSMC_STATUS_OK);
    }

    /* The rigid body: refusals, overflow, in-place stepping. */
    CHECK(geosmc_rigid_body_init_f64(&body, m, &err) == GEOSMC_STATUS_OK);
    CHECK(geosmc_rigid_body_step_f64(&body, q, w, z3, 0.0, qq, ww) == GEOSMC_STATUS_NOT_POSITIVE);
    CHECK(geosmc_rigid_body_step_f64(&body, zero4, w, z3, 1e-3, qq, ww) == GEOSMC_STATUS_ZERO_QUATERNION);
    ww[0] = 1e300, ww[1] = 1e300, ww[2] = 0;
    CHECK(geosmc_rigid_body_step_f64(&body, q, ww, z3, 1.0, qq, ww) == GEOSMC_STATUS_STATE_NOT_FINITE);
    memcpy(qq, q, sizeof qq);
    memcpy(ww, w, sizeof ww);
    CHECK(geosmc_rigid_body_step_f64(&body, qq, ww, z3, 1e-3, qq, ww) == GEOSMC_STATUS_OK);
    CHECK(fabs(qq[0] * qq[0] + qq[1] * qq[1] + qq[2] * qq[2] + qq[3] * qq[3] - 1.0) < 1e-15);
    CHECK(qq[0] != q[0]);

    check_wheels();
    check_mekf();
}

int main(int argc, char **argv)
{
    long steps_f32 = argc > 1 ? atol(argv[1]) : 1000;
    long steps_f64 = argc > 2 ? atol(argv[2]) : 1000;
    long every = argc > 3 ? atol(argv[3]) : 100;
    size_t i, n = geosmc_controller_count();
    char name[32];
    for (i = 0; i < n; i++) {
        if (geosmc_controller_name(i, name, sizeof name) != GEOSMC_STATUS_OK)
            return 1;
        int wheeled, estimated;
        for (wheeled = 0; wheeled <= table1_on_wheels(name); wheeled++) {
            long n32 = wheeled ? table1_steps_on_wheels(steps_f32) : steps_f32;
            long n64 = wheeled ? table1_steps_on_wheels(steps_f64) : steps_f64;
            if (run_f32(name, wheeled, 0, n32, every) || run_f64(name, wheeled, 0, n64, every)) {
                fprintf(stderr, "the Table 1 run of %s%s failed\n", name, wheeled ? " on wheels" : "");
                return 1;
            }
        }
        for (estimated = 1; estimated <= table1_on_mekf(name); estimated++) {
            long n32 = table1_steps_on_wheels(steps_f32), n64 = table1_steps_on_wheels(steps_f64);
            if (run_f32(name, 0, 1, n32, every) || run_f64(name, 0, 1, n64, every)) {
                fprintf(stderr, "the Table 1 run of %s on the MEKF failed\n", name);
                return 1;
            }
        }
    }
    check_refusals();
    if (failures) {
        fprintf(stderr, "%d checks failed\n", failures);
        return 1;
    }
    fprintf(stderr, "host C API: %zu controllers, every check passed\n", n);
    return 0;
}
