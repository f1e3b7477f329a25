/* The body of table1.c for one precision: included with REAL (float or double) and
 * SUFFIX (f32 or f64) defined, so the loop is written once for both. */
#define CAT2(a, b) a##b
#define CAT(a, b) CAT2(a, b)
#define FN(name) CAT(name, CAT(_, SUFFIX))
#define RUN CAT(Table1, PRECISION_TYPE)
#define WHEELS CAT(GeosmcWheels, PRECISION_TYPE)
#define MEKF CAT(GeosmcMekf, PRECISION_TYPE)

GeosmcStatus FN(table1_init)(RUN *run, const char *name, WHEELS *wheels, MEKF *mekf)
{
    static const REAL boresight[3] = {0, 0, 1}, zero3[3] = {0, 0, 0};
    static const REAL axes[12] = {1, 1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1};
    static const REAL spin_inertia[4] = {1.2e-3, 1.2e-3, 1.2e-3, 1.2e-3};
    static const REAL max_torque[4] = {0.05, 0.05, 0.05, 0.05};
    static const REAL max_speed[4] = {628.3185307179587, 628.3185307179587, 628.3185307179587, 628.3185307179587};
    static const REAL m[9] = {3.6046, -0.0706, 0.1491, -0.0706, 8.6868, 0.0449, 0.1491, 0.0449, 9.3484};
    static const REAL q0[4] = {0.0, 0.2672612419124244, 0.5345224838248488, 0.8017837257372732};
    static const REAL q_d0[4] = {1.0, 0.0, 0.0, 0.0};
    static const REAL omega_d[3] = {0.0, 0.0, 0.1};
    GeosmcStatus s;
    int i;
    if ((s = FN(geosmc_table1_init)(&run->controller, name, m, NULL)) != GEOSMC_STATUS_OK)
        return s;
    if ((s = FN(geosmc_rigid_body_init)(&run->body, m, NULL)) != GEOSMC_STATUS_OK)
        return s;
    if ((s = FN(geosmc_reference_init)(&run->reference, q_d0, omega_d, NULL)) != GEOSMC_STATUS_OK)
        return s;
    run->wheels = wheels;
    if (wheels && (s = FN(geosmc_wheels_init)(wheels, m, 4, axes, spin_inertia, max_torque, max_speed, NULL,
                                             NULL, NULL)) != GEOSMC_STATUS_OK)
        return s;
    for (i = 0; i < 4; i++) {
        run->q[i] = q0[i];
        run->speeds[i] = 0;
        run->u[i] = 0;
    }
    for (i = 0; i < 3; i++)
        run->omega[i] = 0;
    run->mekf = mekf;
    if (mekf) {
        /* 5" and 40" (rad). */
        if ((s = FN(geosmc_star_tracker_covariance)((REAL)2.4240684055476800e-05, (REAL)1.9392547244381440e-04,
                                                    boresight, run->r)) != GEOSMC_STATUS_OK)
            return s;
        if ((s = FN(geosmc_mekf_init)(mekf, q0, zero3, (REAL)1e-3, (REAL)1e-2, (REAL)1e-5, (REAL)1e-7, NULL)) !=
            GEOSMC_STATUS_OK)
            return s;
    }
    run->dt = (REAL)TABLE1_DT;
    run->k = 0;
    return GEOSMC_STATUS_OK;
}

/* The MEKF's step k: the gyro read, the propagation over the last step, a star-tracker
 * update every TABLE1_ST_PERIOD steps, the estimate. */
static GeosmcStatus FN(table1_estimate)(RUN *run)
{
    static const REAL bias[3] = {1e-3, -2e-3, 5e-4};
    GeosmcStatus s;
    int i;
    for (i = 0; i < 3; i++)
        run->omega_gyro[i] = run->omega[i] + bias[i];
    if (run->k > 0 && (s = FN(geosmc_mekf_propagate)(run->mekf, run->omega_gyro, run->dt)) != GEOSMC_STATUS_OK)
        return s;
    if (run->k % TABLE1_ST_PERIOD == 0 &&
        (s = FN(geosmc_mekf_update)(run->mekf, run->q, run->r, NULL)) != GEOSMC_STATUS_OK)
        return s;
    if ((s = FN(geosmc_mekf_estimate)(run->mekf, run->q_hat, run->bias_hat, NULL)) != GEOSMC_STATUS_OK)
        return s;
    return FN(geosmc_mekf_rate)(run->mekf, run->omega_gyro, run->omega_hat);
}

GeosmcStatus FN(table1_command)(RUN *run)
{
    REAL t = (REAL)run->k * run->dt;
    const REAL *q = run->q, *omega = run->omega;
    GeosmcStatus s = FN(geosmc_reference_desired)(&run->reference, run->q_d, run->omega_d, run->omega_d_dot);
    if (s != GEOSMC_STATUS_OK)
        return s;
    if (run->mekf) {
        if ((s = FN(table1_estimate)(run)) != GEOSMC_STATUS_OK)
            return s;
        q = run->q_hat, omega = run->omega_hat;
    }
    if (!run->wheels)
        return FN(geosmc_controller_torque)(&run->controller, q, omega, run->q_d, run->omega_d, run->omega_d_dot,
                                            t, run->tau);
    if ((s = FN(geosmc_wheels_momentum)(run->wheels, omega, run->speeds, run->h)) != GEOSMC_STATUS_OK)
        return s;
    s = FN(geosmc_controller_torque_wheels)(&run->controller, q, omega, run->h, run->q_d, run->omega_d,
                                            run->omega_d_dot, t, run->tau_c);
    if (s != GEOSMC_STATUS_OK)
        return s;
    return FN(geosmc_wheels_allocate)(run->wheels, run->tau_c, run->speeds, (uint64_t)run->k, run->u, run->tau);
}

GeosmcStatus FN(table1_advance)(RUN *run)
{
    static const REAL none[3] = {0, 0, 0};
    GeosmcStatus s = run->wheels
                         ? FN(geosmc_wheels_step)(run->wheels, run->q, run->omega, run->speeds, run->u, none, run->dt,
                                                  (uint64_t)run->k, run->q, run->omega, run->speeds)
                         : FN(geosmc_rigid_body_step)(&run->body, run->q, run->omega, run->tau, run->dt, run->q,
                                                      run->omega);
    if (s != GEOSMC_STATUS_OK)
        return s;
    run->k += 1;
    return FN(geosmc_reference_advance)(&run->reference, (REAL)run->k * run->dt);
}

void FN(table1_format)(const RUN *run, const char *name, char *line)
{
    const REAL *parts[4] = {run->q, run->omega, run->tau, run->mekf ? run->q_hat : run->speeds};
    const int sizes[4] = {4, 3, 3, 4};
    char *end = line;
    int p, i;
    *end = 0;
    end = table1_append(end, "state " PRECISION_NAME " ");
    end = table1_append(end, name);
    end = table1_append(end, run->wheels ? "+rw" : "");
    end = table1_append(end, run->mekf ? "+mekf " : " ");
    end = table1_append_uint(end, (unsigned long long)run->k);
    for (p = 0; p < (run->wheels || run->mekf ? 4 : 3); p++) {
        for (i = 0; i < sizes[p]; i++) {
            union { REAL x; BITS u; } v;
            v.x = parts[p][i];
            end = table1_append(end, " ");
            end = table1_append_hex(end, v.u, 2 * (int)sizeof(REAL));
        }
    }
}

#undef RUN
#undef WHEELS
#undef MEKF
#undef FN
#undef CAT
#undef CAT2
