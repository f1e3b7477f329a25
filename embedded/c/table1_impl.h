/* The body of table1.c for one precision: included with REAL (float or double) and
 * SUFFIX (f32 or f64) defined, so the loop is written once for both. */
#define CAT2(a, b) a##b
#define CAT(a, b) CAT2(a, b)
#define FN(name) CAT(name, CAT(_, SUFFIX))
#define RUN CAT(Table1, PRECISION_TYPE)

GeosmcStatus FN(table1_init)(RUN *run, const char *name)
{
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
    for (i = 0; i < 4; i++)
        run->q[i] = q0[i];
    for (i = 0; i < 3; i++)
        run->omega[i] = 0;
    run->dt = (REAL)TABLE1_DT;
    run->k = 0;
    return GEOSMC_STATUS_OK;
}

GeosmcStatus FN(table1_command)(RUN *run)
{
    GeosmcStatus s = FN(geosmc_reference_desired)(&run->reference, run->q_d, run->omega_d, run->omega_d_dot);
    if (s != GEOSMC_STATUS_OK)
        return s;
    return FN(geosmc_controller_torque)(&run->controller, run->q, run->omega, run->q_d, run->omega_d,
                                        run->omega_d_dot, (REAL)run->k * run->dt, run->tau);
}

GeosmcStatus FN(table1_advance)(RUN *run)
{
    GeosmcStatus s = FN(geosmc_rigid_body_step)(&run->body, run->q, run->omega, run->tau, run->dt, run->q, run->omega);
    if (s != GEOSMC_STATUS_OK)
        return s;
    run->k += 1;
    return FN(geosmc_reference_advance)(&run->reference, (REAL)run->k * run->dt);
}

void FN(table1_format)(const RUN *run, const char *name, char *line)
{
    const REAL *parts[3] = {run->q, run->omega, run->tau};
    const int sizes[3] = {4, 3, 3};
    char *end = line;
    int p, i;
    *end = 0;
    end = table1_append(end, "state " PRECISION_NAME " ");
    end = table1_append(end, name);
    end = table1_append(end, " ");
    end = table1_append_uint(end, (unsigned long long)run->k);
    for (p = 0; p < 3; p++) {
        for (i = 0; i < sizes[p]; i++) {
            union { REAL x; BITS u; } v;
            v.x = parts[p][i];
            end = table1_append(end, " ");
            end = table1_append_hex(end, v.u, 2 * (int)sizeof(REAL));
        }
    }
}

#undef RUN
#undef FN
#undef CAT
#undef CAT2
