/* Stiff integrator of Co-Simulation: the Rosenbrock method RODAS3 (Sandu et
 * al. 1997, "Benchmarking stiff ODE solvers for atmospheric chemistry
 * problems II: Rosenbrock solvers", Atmos. Environ. 31; four stages, order 3
 * with an embedded order-2 solution, stiffly accurate and L-stable).  One step
 * costs one exact Jacobian df/dx (and df/dt) from the CasADi-generated
 * FN_JAC, one dense LU factorisation of W = I/(h gamma) - J, four solves and
 * three right-hand sides.  Included by wrapper.c after cs_rhs; fmi2DoStep's
 * loop (step-size control, time events, event location, asserts) is shared
 * with the explicit method.
 *
 * Stage equations (K_i the stage increments, gamma = 1/2):
 *   W K_i = f(t + alpha_i h, x + sum_j a_ij K_j) + sum_j (c_ij / h) K_j + h gamma_i df/dt
 *   x1 = x + sum_i m_i K_i,  error estimate sum_i e_i K_i = K_4.
 */

#define ROS_STAGES 4
static const double ROS_GAMMA = 0.5;
static const double ROS_A[ROS_STAGES][ROS_STAGES] = {{0}, {0.0}, {2.0, 0.0}, {2.0, 0.0, 1.0}};
static const double ROS_C[ROS_STAGES][ROS_STAGES] = {{0}, {4.0}, {1.0, -1.0}, {1.0, -1.0, -8.0 / 3.0}};
static const double ROS_ALPHA[ROS_STAGES] = {0.0, 0.0, 1.0, 1.0};
static const double ROS_GAMMA_I[ROS_STAGES] = {0.5, 1.5, 0.0, 0.0};
static const double ROS_M[ROS_STAGES] = {2.0, 0.0, 1.0, 1.0};

/* Work memory of one Rosenbrock step, allocated once per instance. */
typedef struct {
    double J[NX * NX];  /* df/dx, column-major */
    double LU[NX * NX]; /* LU factors of W, row-major */
    double dfdt[NX];
    double f0[NX];
    double fs[NX];
    double xs[NX];
    double r[NX];
    double K[ROS_STAGES][NX];
    int piv[NX];
} RosenbrockWork;

/* LU factorisation with partial pivoting, in place (row-major); 1 if singular. */
static int ros_lu(double *a, int *piv, int n) {
    for (int k = 0; k < n; k++) {
        int p = k;
        double big = fabs(a[k * n + k]);
        for (int i = k + 1; i < n; i++)
            if (fabs(a[i * n + k]) > big) {
                big = fabs(a[i * n + k]);
                p = i;
            }
        if (!(big > 0.0) || !isfinite(big)) return 1;
        piv[k] = p;
        if (p != k)
            for (int j = 0; j < n; j++) {
                double tmp = a[k * n + j];
                a[k * n + j] = a[p * n + j];
                a[p * n + j] = tmp;
            }
        for (int i = k + 1; i < n; i++) {
            double l = a[i * n + k] / a[k * n + k];
            a[i * n + k] = l;
            if (l != 0.0)
                for (int j = k + 1; j < n; j++) a[i * n + j] -= l * a[k * n + j];
        }
    }
    return 0;
}

/* Solves W x = b in place.  The factorisation swapped whole rows (L included),
 * so all row exchanges are applied to b before the forward substitution. */
static void ros_solve(const double *lu, const int *piv, int n, double *b) {
    for (int k = 0; k < n; k++)
        if (piv[k] != k) {
            double tmp = b[k];
            b[k] = b[piv[k]];
            b[piv[k]] = tmp;
        }
    for (int k = 0; k < n; k++)
        for (int i = k + 1; i < n; i++) b[i] -= lu[i * n + k] * b[k];
    for (int i = n - 1; i >= 0; i--) {
        double s = b[i];
        for (int j = i + 1; j < n; j++) s -= lu[i * n + j] * b[j];
        b[i] = s / lu[i * n + i];
    }
}

/* One RODAS3 step from (t, x) of size h; t0 is where the first stage is
 * evaluated (just after t at a time event), t1 where stages 3 and 4 are (t + h,
 * or just before it when t + h is a time event).  Writes the
 * new state x1, the weighted error norm (as the explicit method's) and
 * rho = min(|J|_1, |J|_inf), an upper bound of the spectral radius of J used to
 * decide when the explicit method would be stable again.  0 on success. */
static int ros_step(Instance *c, double t0, double t1, const double *x, double h, double *x1, double *err,
                    double *rho) {
    RosenbrockWork *w = (RosenbrockWork *)c->ros_work;
    const int n = N_STATES;
    {
        const double *in[4] = {&t0, x, &c->v[OFF_INPUT], params_for_derivatives(c, t0, x)};
        double *out[2] = {w->J, w->dfdt};
        c->n_jac++;
        if (call_fn(c, FN_JAC, in, 4, out, 2)) return 1;
    }
    double norm1 = 0.0, norm_inf = 0.0;
    for (int j = 0; j < n; j++) {
        double col = 0.0;
        for (int i = 0; i < n; i++) col += fabs(w->J[j * n + i]);
        norm1 = fmax(norm1, col);
    }
    for (int i = 0; i < n; i++) {
        double row = 0.0;
        for (int j = 0; j < n; j++) row += fabs(w->J[j * n + i]);
        norm_inf = fmax(norm_inf, row);
    }
    *rho = fmin(norm1, norm_inf);
    const double diag = 1.0 / (h * ROS_GAMMA);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) w->LU[i * n + j] = (i == j ? diag : 0.0) - w->J[j * n + i];
    c->n_lu++;
    if (ros_lu(w->LU, w->piv, n)) return 1;
    if (cs_rhs(c, t0, x, w->f0)) return 1;
    for (int s = 0; s < ROS_STAGES; s++) {
        const double *fs = w->f0;
        int new_point = ROS_ALPHA[s] != 0.0;
        for (int j = 0; j < s; j++)
            if (ROS_A[s][j] != 0.0) new_point = 1;
        if (new_point) {
            /* Stage 2 (a21 = 0, alpha2 = 0) reuses f0. */
            for (int i = 0; i < n; i++) {
                double sum = 0.0;
                for (int j = 0; j < s; j++) sum += ROS_A[s][j] * w->K[j][i];
                w->xs[i] = x[i] + sum;
            }
            if (cs_rhs(c, ROS_ALPHA[s] == 1.0 ? t1 : t0 + ROS_ALPHA[s] * h, w->xs, w->fs)) return 1;
            fs = w->fs;
        }
        for (int i = 0; i < n; i++) {
            double sum = 0.0;
            for (int j = 0; j < s; j++) sum += ROS_C[s][j] * w->K[j][i];
            w->K[s][i] = fs[i] + sum / h + h * ROS_GAMMA_I[s] * w->dfdt[i];
        }
        ros_solve(w->LU, w->piv, n, w->K[s]);
    }
    double e = 0.0;
    for (int i = 0; i < n; i++) {
        double sum = 0.0;
        for (int s = 0; s < ROS_STAGES; s++) sum += ROS_M[s] * w->K[s][i];
        x1[i] = x[i] + sum;
        if (!isfinite(x1[i])) return 1;
    }
    for (int i = 0; i < n; i++) e = fmax(e, fabs(w->K[ROS_STAGES - 1][i]) / error_scale(c, x[i], x1[i]));
    *err = e;
    return 0;
}

static size_t ros_work_size(void) { return sizeof(RosenbrockWork); }
