/* Stiff integrator of Co-Simulation: the Rosenbrock method RODAS3 (Sandu et
 * al. 1997, "Benchmarking stiff ODE solvers for atmospheric chemistry
 * problems II: Rosenbrock solvers", Atmos. Environ. 31; four stages, order 3
 * with an embedded order-2 solution, stiffly accurate and L-stable).  One step
 * costs one exact Jacobian df/dx (and df/dt) from the CasADi-generated
 * FN_JAC, one dense LU factorisation of W = I/(h gamma) - J, four solves and
 * three right-hand sides.  Where the Jacobian is banded once the states are
 * reordered (an elastic pipe's staggered grid), the step instead takes J and
 * df/dt from ml + mu + 2 right-hand sides (forward differences, the columns that
 * share no row perturbed together) and factorises W in band form (below).
 * Included by wrapper.c after cs_rhs; fmi2DoStep's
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
    /* Band form: 0 not decided yet, 1 band, -1 dense.  Band position k holds state order[k]; J and
     * LU then hold the band (and LU's fill) in band positions, row-major, of an n x n array. */
    int band, ml, mu, since_check;
    int order[NX];
    unsigned char seen[NX * NX]; /* union of the nonzeros of the exact Jacobians, [i * n + j] band positions */
    double xp[NX], fp[NX], dj[NX];
    int queue[NX], degree[NX], visited[NX];
} RosenbrockWork;

/* Exact Jacobians between two checks of the band: one costs n^2, a band Jacobian n (ml + mu + 2) / n. */
#define ROS_BAND_RECHECK 64

/* Bandwidths of the pattern p (row-major over states) with state order[k] at position k. */
static void ros_bandwidths(const unsigned char *p, const int *order, const int *pos, int n, int *ml, int *mu) {
    int lo = 0, up = 0;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            if (p[i * n + j]) {
                const int d = pos[i] - pos[j];
                if (d > lo) lo = d;
                if (-d > up) up = -d;
            }
    (void)order;
    *ml = lo;
    *mu = up;
}

/* Reverse Cuthill-McKee order of the symmetrised pattern w->seen (over states): breadth first from a
 * state of least degree in each component, neighbours by increasing degree, then reversed. */
static void ros_rcm(RosenbrockWork *w, int n, int *order) {
    for (int i = 0; i < n; i++) {
        int d = 0;
        for (int j = 0; j < n; j++) d += i != j && (w->seen[i * n + j] || w->seen[j * n + i]);
        w->degree[i] = d;
        w->visited[i] = 0;
    }
    int count = 0;
    while (count < n) {
        int start = -1;
        for (int i = 0; i < n; i++)
            if (!w->visited[i] && (start < 0 || w->degree[i] < w->degree[start])) start = i;
        int head = count, tail = count;
        w->queue[tail++] = start;
        w->visited[start] = 1;
        while (head < tail) {
            const int node = w->queue[head++];
            const int first = tail;
            for (int j = 0; j < n; j++)
                if (!w->visited[j] && j != node && (w->seen[node * n + j] || w->seen[j * n + node])) {
                    w->visited[j] = 1;
                    /* insertion by degree (then by index): neighbour lists are short */
                    int k = tail++;
                    while (k > first && (w->degree[w->queue[k - 1]] > w->degree[j] ||
                                         (w->degree[w->queue[k - 1]] == w->degree[j] && w->queue[k - 1] > j))) {
                        w->queue[k] = w->queue[k - 1];
                        k--;
                    }
                    w->queue[k] = j;
                }
        }
        count = tail;
    }
    for (int k = 0; k < n; k++) order[k] = w->queue[n - 1 - k];
}

/* Adds the nonzeros of the exact Jacobian w->J (column-major) to w->seen and decides the form: the
 * band (in the FMU's order or RCM's, the narrower) where it is narrower than half the states. */
static void ros_choose_form(RosenbrockWork *w, int n) {
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            if (w->J[j * n + i] != 0.0 || i == j) w->seen[i * n + j] = 1;
    int *pos = w->visited; /* free until ros_rcm, which fills it anew */
    for (int k = 0; k < n; k++) pos[k] = k;
    int ml0, mu0;
    ros_bandwidths(w->seen, NULL, pos, n, &ml0, &mu0);
    int rcm[NX], ml1, mu1;
    ros_rcm(w, n, rcm);
    for (int k = 0; k < n; k++) pos[rcm[k]] = k;
    ros_bandwidths(w->seen, rcm, pos, n, &ml1, &mu1);
    const int rcm_better = ml1 + mu1 < ml0 + mu0;
    w->ml = rcm_better ? ml1 : ml0;
    w->mu = rcm_better ? mu1 : mu0;
    for (int k = 0; k < n; k++) w->order[k] = rcm_better ? rcm[k] : k;
    w->band = 2 * (w->ml + w->mu + 1) <= n ? 1 : -1;
    w->since_check = 0;
}

/* 1 if the exact Jacobian w->J has a nonzero outside the band of the current order. */
static int ros_outside_band(RosenbrockWork *w, int n) {
    int *pos = w->visited;
    for (int k = 0; k < n; k++) pos[w->order[k]] = k;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++)
            if (w->J[j * n + i] != 0.0) {
                const int d = pos[i] - pos[j];
                if (d > w->ml || -d > w->mu) return 1;
            }
    return 0;
}

/* Band Jacobian in band positions (w->J[r * n + k], row r and column k of the reordered states) and
 * df/dt, by forward differences from f0 = f(t0, x); ml + mu + 2 right-hand sides. */
static int ros_band_jacobian(Instance *c, RosenbrockWork *w, double t0, const double *x, double h, int n) {
    const int width = w->ml + w->mu + 1;
    const double root_eps = 1.4901161193847656e-08; /* sqrt of the double's epsilon 2^-52 */
    for (int g = 0; g < width && g < n; g++) {
        memcpy(w->xp, x, (size_t)n * sizeof(double));
        for (int k = g; k < n; k += width) {
            const int j = w->order[k];
            w->xp[j] = x[j] + root_eps * (1.0 + fabs(x[j]));
            w->dj[k] = w->xp[j] - x[j]; /* the step as represented */
        }
        if (cs_rhs(c, t0, w->xp, w->fp)) return 1;
        for (int k = g; k < n; k += width) {
            const int r0 = k - w->mu > 0 ? k - w->mu : 0, r1 = k + w->ml < n - 1 ? k + w->ml : n - 1;
            for (int r = r0; r <= r1; r++) {
                const int i = w->order[r];
                w->J[r * n + k] = (w->fp[i] - w->f0[i]) / w->dj[k];
            }
        }
    }
    /* Within the step, which no time event crosses. */
    const double dt = fmin(root_eps * fmax(fabs(t0), 1.0), 0.5 * h);
    const double t_probe = t0 + dt;
    if (cs_rhs(c, t_probe, x, w->fp)) return 1;
    for (int i = 0; i < n; i++) w->dfdt[i] = (w->fp[i] - w->f0[i]) / (t_probe - t0);
    return 0;
}

/* W = I/(h gamma) - J of the band into LU (band positions with the fill of partial pivoting, ml more
 * upper diagonals, zeroed) and its LU factorisation in place, rows exchanged from the pivot column on
 * only (LAPACK's dgbtrf order): the solve applies each exchange before its elimination.  1 if singular. */
static int ros_band_lu(RosenbrockWork *w, double diag, int n) {
    const int ml = w->ml, mu = w->mu, ku = ml + mu;
    double *a = w->LU;
    for (int i = 0; i < n; i++) {
        const int j0 = i - ml > 0 ? i - ml : 0, j1 = i + ku < n - 1 ? i + ku : n - 1;
        for (int j = j0; j <= j1; j++) a[i * n + j] = (i == j ? diag : 0.0) - (j <= i + mu ? w->J[i * n + j] : 0.0);
    }
    for (int k = 0; k < n; k++) {
        const int last_row = k + ml < n - 1 ? k + ml : n - 1, last_col = k + ku < n - 1 ? k + ku : n - 1;
        int p = k;
        double big = fabs(a[k * n + k]);
        for (int i = k + 1; i <= last_row; i++)
            if (fabs(a[i * n + k]) > big) {
                big = fabs(a[i * n + k]);
                p = i;
            }
        if (!(big > 0.0) || !isfinite(big)) return 1;
        w->piv[k] = p;
        if (p != k)
            for (int j = k; j <= last_col; j++) {
                const double tmp = a[k * n + j];
                a[k * n + j] = a[p * n + j];
                a[p * n + j] = tmp;
            }
        for (int i = k + 1; i <= last_row; i++) {
            const double l = a[i * n + k] / a[k * n + k];
            a[i * n + k] = l;
            if (l != 0.0)
                for (int j = k + 1; j <= last_col; j++) a[i * n + j] -= l * a[k * n + j];
        }
    }
    return 0;
}

/* Solves W y = b for b in the FMU's order of the states, in place, through the band factors. */
static void ros_band_solve(RosenbrockWork *w, int n, double *b) {
    const int ml = w->ml, ku = w->ml + w->mu;
    const double *a = w->LU;
    double *y = w->xp;
    for (int k = 0; k < n; k++) y[k] = b[w->order[k]];
    for (int k = 0; k < n; k++) {
        const int p = w->piv[k];
        if (p != k) {
            const double tmp = y[k];
            y[k] = y[p];
            y[p] = tmp;
        }
        const int last_row = k + ml < n - 1 ? k + ml : n - 1;
        for (int i = k + 1; i <= last_row; i++) y[i] -= a[i * n + k] * y[k];
    }
    for (int i = n - 1; i >= 0; i--) {
        const int last_col = i + ku < n - 1 ? i + ku : n - 1;
        double s = y[i];
        for (int j = i + 1; j <= last_col; j++) s -= a[i * n + j] * y[j];
        y[i] = s / a[i * n + i];
    }
    for (int k = 0; k < n; k++) b[w->order[k]] = y[k];
}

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
/* Names the linear algebra chosen (category logStatistics), each time it is chosen. */
static void ros_log_form(Instance *c, const RosenbrockWork *w, int n) {
    if (!c->logging) return;
    char msg[160];
    int permuted = 0;
    for (int k = 0; k < n; k++) permuted |= w->order[k] != k;
    if (w->band > 0)
        snprintf(msg, sizeof msg, "RODAS3 linear algebra: band (lower %d, upper %d, %s) of %d states", w->ml, w->mu,
                 permuted ? "reverse Cuthill-McKee order" : "the FMU's order", n);
    else
        snprintf(msg, sizeof msg, "RODAS3 linear algebra: dense (band of width %d not narrower than half of %d states)",
                 w->ml + w->mu + 1, n);
    log_message(c, fmi2OK, "logStatistics", msg);
}

static int ros_band_step(Instance *c, RosenbrockWork *w, double t0, double t1, const double *x, double h, double *x1,
                         double *err, double *rho);
static int ros_dense_step(Instance *c, RosenbrockWork *w, double t0, double t1, const double *x, double h, double *x1,
                          double *err, double *rho, int have_jacobian);

static int ros_step(Instance *c, double t0, double t1, const double *x, double h, double *x1, double *err,
                    double *rho) {
    RosenbrockWork *w = (RosenbrockWork *)c->ros_work;
    const int n = N_STATES;
    /* _cs_integrator = 3: the dense form on this run, the band decision kept for a later one. */
    if ((int)c->v[VR_CS_INTEGRATOR] == CS_IMPLICIT_DENSE) return ros_dense_step(c, w, t0, t1, x, h, x1, err, rho, 0);
    if (n >= 4 && w->band >= 0 && (w->band == 0 || ++w->since_check >= ROS_BAND_RECHECK)) {
        /* The exact Jacobian decides the form, and checks now and then that the band still holds it. */
        const double *in[4] = {&t0, x, &c->v[OFF_INPUT], params_for_derivatives(c, t0, x)};
        double *out[2] = {w->J, w->dfdt};
        c->n_jac++;
        if (cs_jacobian_blocks_solve(c, t0, x)) return 1;
        if (call_fn(c, FN_JAC, in, 4, out, 2)) return 1;
        if (w->band == 0 || ros_outside_band(w, n)) {
            ros_choose_form(w, n);
            ros_log_form(c, w, n);
        }
        w->since_check = 0;
        if (w->band < 0) return ros_dense_step(c, w, t0, t1, x, h, x1, err, rho, 1);
    }
    if (w->band > 0) return ros_band_step(c, w, t0, t1, x, h, x1, err, rho);
    return ros_dense_step(c, w, t0, t1, x, h, x1, err, rho, 0);
}

/* The stages from the factors of W (dense or band), the new state and the error norm. */
static int ros_stages(Instance *c, RosenbrockWork *w, double t0, double t1, const double *x, double h, double *x1,
                      double *err, int band) {
    const int n = N_STATES;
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
        if (band) ros_band_solve(w, n, w->K[s]);
        else ros_solve(w->LU, w->piv, n, w->K[s]);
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

/* One step in band form: J and df/dt by differences, W factorised in band form. */
static int ros_band_step(Instance *c, RosenbrockWork *w, double t0, double t1, const double *x, double h, double *x1,
                         double *err, double *rho) {
    const int n = N_STATES;
    if (cs_rhs(c, t0, x, w->f0)) return 1;
    c->n_jac++;
    if (ros_band_jacobian(c, w, t0, x, h, n)) return 1;
    /* min(|J|_1, |J|_inf) over the band, where J has its nonzeros (the columns' and rows' sums as dense) */
    double norm1 = 0.0, norm_inf = 0.0;
    for (int k = 0; k < n; k++) {
        double col = 0.0, row = 0.0;
        for (int r = (k - w->mu > 0 ? k - w->mu : 0); r <= (k + w->ml < n - 1 ? k + w->ml : n - 1); r++)
            col += fabs(w->J[r * n + k]);
        for (int j = (k - w->ml > 0 ? k - w->ml : 0); j <= (k + w->mu < n - 1 ? k + w->mu : n - 1); j++)
            row += fabs(w->J[k * n + j]);
        norm1 = fmax(norm1, col);
        norm_inf = fmax(norm_inf, row);
    }
    *rho = fmin(norm1, norm_inf);
    c->n_lu++;
    if (ros_band_lu(w, 1.0 / (h * ROS_GAMMA), n)) return 1;
    return ros_stages(c, w, t0, t1, x, h, x1, err, 1);
}

/* One step in dense form with the exact Jacobian (have_jacobian: already in w->J and w->dfdt). */
static int ros_dense_step(Instance *c, RosenbrockWork *w, double t0, double t1, const double *x, double h, double *x1,
                          double *err, double *rho, int have_jacobian) {
    const int n = N_STATES;
    if (!have_jacobian) {
        const double *in[4] = {&t0, x, &c->v[OFF_INPUT], params_for_derivatives(c, t0, x)};
        double *out[2] = {w->J, w->dfdt};
        c->n_jac++;
        if (cs_jacobian_blocks_solve(c, t0, x)) return 1;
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
    return ros_stages(c, w, t0, t1, x, h, x1, err, 0);
}

static size_t ros_work_size(void) { return sizeof(RosenbrockWork); }
