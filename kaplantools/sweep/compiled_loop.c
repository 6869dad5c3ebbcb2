/* SPDX-License-Identifier: BSD-3-Clause. Copyright (c) 2026, the KaplanHydro authors (LICENSE).
 * Third-party notices: the SUNDIALS 7 prototypes below are declared after SUNDIALS' headers,
 * Copyright (c) 2002-2024, Lawrence Livermore National Security and Southern Methodist University,
 * BSD 3-Clause licence; the fmi2 declarations follow the FMI 2.0 standard's C headers, Copyright (C)
 * 2008-2011 MODELISAR consortium and 2012- the Modelica Association Project FMI, BSD 2-Clause licence.
 */
/* The compiled sweep loop: many Model Exchange runs of one FMU, integrated with CVODE, in C.
 *
 * It makes the FMI calls of the lean Python loop (kaplantools/sweep/fmu_driver.py) in the same
 * order, with the same CVODE set-up (that of fmpy.sundials.CVodeSolver: BDF, Newton,
 * abstol = rtol * nominal, at most T/50 per step, 500 steps per output point; the linear solver
 * dense, or band with the states reordered, as kaplantools/sweep/band.py chooses) and against the
 * same SUNDIALS libraries (those shipped with fmpy), so the trajectories are the same to the bit.
 * The per-output summaries are computed here as well: the composite Simpson rule of
 * kaplantools.sweep.runners.simpson, its sum taken in numpy's pairwise order so that the
 * integral is the same to the bit too.
 *
 * One call runs a chunk of cases (ks_run_chunk); Python sees one ctypes call per chunk.
 * Only the FMI 2.0 and SUNDIALS 7 declarations this loop uses are written out below: fmpy ships
 * the SUNDIALS libraries but not their headers.
 */
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* ------------------------------------------------------------------ SUNDIALS 7 */

typedef double sunrealtype;
typedef int64_t sunindextype;
typedef struct _generic_N_Vector *N_Vector;
typedef struct _generic_SUNMatrix *SUNMatrix;
typedef struct _generic_SUNLinearSolver *SUNLinearSolver;
typedef struct SUNContext_ *SUNContext;
typedef int (*CVRhsFn)(sunrealtype t, N_Vector y, N_Vector ydot, void *user_data);
typedef int (*CVRootFn)(sunrealtype t, N_Vector y, sunrealtype *gout, void *user_data);
typedef void (*SUNErrHandlerFn)(int line, const char *func, const char *file, const char *msg, int err_code,
                                void *err_user_data, SUNContext sunctx);

int SUNContext_Create(int comm, SUNContext *ctx);
int SUNContext_Free(SUNContext *ctx);
int SUNContext_ClearErrHandlers(SUNContext ctx);
int SUNContext_PushErrHandler(SUNContext ctx, SUNErrHandlerFn fn, void *data);
N_Vector N_VNew_Serial(sunindextype length, SUNContext ctx);
void N_VDestroy(N_Vector v);
sunrealtype *N_VGetArrayPointer(N_Vector v);
SUNMatrix SUNDenseMatrix(sunindextype m, sunindextype n, SUNContext ctx);
void SUNMatDestroy(SUNMatrix a);
SUNLinearSolver SUNLinSol_Dense(N_Vector y, SUNMatrix a, SUNContext ctx);
SUNMatrix SUNBandMatrix(sunindextype n, sunindextype mu, sunindextype ml, SUNContext ctx);
SUNLinearSolver SUNLinSol_Band(N_Vector y, SUNMatrix a, SUNContext ctx);
int SUNLinSolFree(SUNLinearSolver s);
void *CVodeCreate(int lmm, SUNContext ctx);
int CVodeInit(void *mem, CVRhsFn f, sunrealtype t0, N_Vector y0);
int CVodeReInit(void *mem, sunrealtype t0, N_Vector y0);
int CVodeSVtolerances(void *mem, sunrealtype reltol, N_Vector abstol);
int CVodeRootInit(void *mem, int nrtfn, CVRootFn g);
int CVodeSetLinearSolver(void *mem, SUNLinearSolver ls, SUNMatrix a);
int CVodeSetMaxStep(void *mem, sunrealtype hmax);
int CVodeSetMaxNumSteps(void *mem, long mxsteps);
int CVodeSetNoInactiveRootWarn(void *mem);
int CVodeSetUserData(void *mem, void *data);
int CVode(void *mem, sunrealtype tout, N_Vector yout, sunrealtype *tret, int itask);
int CVodeGetNumSteps(void *mem, long *n);
int CVodeGetNumRhsEvals(void *mem, long *n);
int CVodeGetNumLinRhsEvals(void *mem, long *n);
int CVodeGetNumGEvals(void *mem, long *n);
void CVodeFree(void **mem);

#define CV_BDF 2
#define CV_NORMAL 1
#define CV_ROOT_RETURN 2

/* ------------------------------------------------------------------ FMI 2.0 */

typedef void *fmi2Component;
typedef unsigned int fmi2ValueReference;
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef void (*fmi2CallbackLogger)(void *env, const char *name, fmi2Status status, const char *category,
                                   const char *message, ...);
typedef struct {
    fmi2CallbackLogger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, fmi2Status);
    void *componentEnvironment;
} fmi2CallbackFunctions;
typedef struct {
    int newDiscreteStatesNeeded;
    int terminateSimulation;
    int nominalsOfContinuousStatesChanged;
    int valuesOfContinuousStatesChanged;
    int nextEventTimeDefined;
    double nextEventTime;
} fmi2EventInfo;

typedef struct {
    fmi2Component (*instantiate)(const char *, int, const char *, const char *, const fmi2CallbackFunctions *, int, int);
    void (*free_instance)(fmi2Component);
    fmi2Status (*setup_experiment)(fmi2Component, int, double, double, int, double);
    fmi2Status (*enter_initialization)(fmi2Component);
    fmi2Status (*exit_initialization)(fmi2Component);
    fmi2Status (*terminate)(fmi2Component);
    fmi2Status (*reset)(fmi2Component);
    fmi2Status (*get_real)(fmi2Component, const fmi2ValueReference *, size_t, double *);
    fmi2Status (*set_real)(fmi2Component, const fmi2ValueReference *, size_t, const double *);
    fmi2Status (*set_integer)(fmi2Component, const fmi2ValueReference *, size_t, const int *);
    fmi2Status (*set_boolean)(fmi2Component, const fmi2ValueReference *, size_t, const int *);
    fmi2Status (*enter_event_mode)(fmi2Component);
    fmi2Status (*new_discrete_states)(fmi2Component, fmi2EventInfo *);
    fmi2Status (*enter_continuous_time_mode)(fmi2Component);
    fmi2Status (*completed_integrator_step)(fmi2Component, int, int *, int *);
    fmi2Status (*set_time)(fmi2Component, double);
    fmi2Status (*set_continuous_states)(fmi2Component, const double *, size_t);
    fmi2Status (*get_derivatives)(fmi2Component, double *, size_t);
    fmi2Status (*get_event_indicators)(fmi2Component, double *, size_t);
    fmi2Status (*get_continuous_states)(fmi2Component, double *, size_t);
    fmi2Status (*get_nominals)(fmi2Component, double *, size_t);
} Fmi2;

/* ------------------------------------------------------------------ the driver */

#define KS_MAX_LOGS 64
#define KS_LOG_TEXT 1024
#define KS_NAME 256
#define KS_PATH 4096

enum { KS_OK = 0, KS_FAILED = 1, KS_NONFINITE = 2 };
enum { KS_TYPE_REAL = 0, KS_TYPE_INTEGER = 1, KS_TYPE_BOOLEAN = 2 };
enum { KS_STAT_STEPS, KS_STAT_RHS, KS_STAT_RHS_JAC, KS_STAT_ROOTS, KS_STAT_EVENTS, KS_N_STATS };

typedef struct {
    void *lib;
    Fmi2 f;
    char identifier[KS_NAME];
    char guid[KS_NAME];
    char resource[KS_PATH];
    fmi2CallbackFunctions callbacks;
    fmi2Component comp; /* one instance for all runs, reset in between, replaced after a failure */
    int nx, nz;
    int discrete; /* no states: CVODE integrates a dummy state, as fmpy does */
    /* The band solver's order of the states: CVODE's state k is the FMU's state order[k]; NULL: the
     * FMU's own order. xp and dxp hold the states and derivatives in the FMU's order. */
    const int *order;
    double *xp, *dxp;
    /* messages the FMU logged during the current case */
    int n_logs;
    int log_status[KS_MAX_LOGS];
    char log_text[KS_MAX_LOGS][KS_LOG_TEXT];
    /* the last CVODE error */
    int cv_error;
    char cv_text[2 * KS_LOG_TEXT];
    int callback_failed;
} Driver;

/* What one chunk runs: the settings of every case and where the results go. */
typedef struct {
    int n_cases;
    int n_names;             /* variables that any case of the chunk sets */
    const unsigned *refs;    /* [n_names] value references */
    const int *types;        /* [n_names] KS_TYPE_* */
    const int *phase;        /* [n_names] 1: set before initialization, 2: in initialization mode */
    const double *values;    /* [n_cases][n_names] */
    const unsigned char *given; /* [n_cases][n_names] 1 where the case sets the variable */
    const char *const *pending; /* [n_cases] NULL, or the failure of start values that cannot be set */
    double stop_time;
    double rtol;
    int n_grid;
    const double *grid;      /* [n_grid] output times, 0 first and stop_time last */
    int n_out;
    const unsigned *out_refs; /* [n_out] */
    double time_limit;       /* wall-clock seconds per case, 0: none */
    /* results */
    int *status;             /* [n_cases] KS_OK, KS_FAILED, KS_NONFINITE */
    double *summaries;       /* [n_cases][n_out][5] initial, final, min, max, integral */
    double *samples;         /* [n_cases][n_grid][n_out], or NULL: then only the summaries are kept */
    char *messages;          /* [n_cases][message_size] reason of a failed case */
    int message_size;
    int *bad_point;          /* [n_cases][2] output and grid index of the first non-finite value */
    double *bad_value;       /* [n_cases] that value */
    long *stats;             /* [n_cases][KS_N_STATS] */
    /* linear solver (kaplantools/sweep/band.py): band_lower < 0 dense, else band with these widths */
    int band_lower, band_upper;
    const int *order;        /* [nx] CVODE's state k is the FMU's state order[k], or NULL */
} Chunk;

static void logger(void *env, const char *name, fmi2Status status, const char *category, const char *message, ...) {
    (void)name;
    (void)category;
    Driver *d = (Driver *)env;
    if (!d || d->n_logs >= KS_MAX_LOGS) return;
    va_list args;
    va_start(args, message);
    vsnprintf(d->log_text[d->n_logs], KS_LOG_TEXT, message ? message : "", args);
    va_end(args);
    d->log_status[d->n_logs++] = (int)status;
}

static void error_handler(int line, const char *func, const char *file, const char *msg, int err_code,
                          void *data, SUNContext ctx) {
    (void)line;
    (void)ctx;
    Driver *d = (Driver *)data;
    /* The lean loop's wording, with fmpy's order of the fields (function first, then file). */
    snprintf(d->cv_text, sizeof d->cv_text, "CVode error (code %d) in module %s, function %s: %s", err_code,
             func ? func : "", file ? file : "", msg ? msg : "");
    d->cv_error = 1;
}

static void *symbol(void *lib, const char *name, char *err, size_t err_size, int *missing) {
    void *p = dlsym(lib, name);
    if (!p && !*missing) {
        snprintf(err, err_size, "the FMU binary has no function %s", name);
        *missing = 1;
    }
    return p;
}

Driver *ks_open(const char *binary, const char *identifier, const char *guid, const char *resource, char *err,
                size_t err_size) {
    void *lib = dlopen(binary, RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        snprintf(err, err_size, "cannot load %s: %s", binary, dlerror());
        return NULL;
    }
    Driver *d = (Driver *)calloc(1, sizeof(Driver));
    if (!d) {
        dlclose(lib);
        snprintf(err, err_size, "out of memory");
        return NULL;
    }
    d->lib = lib;
    int missing = 0;
#define LOAD(field, name) *(void **)(&d->f.field) = symbol(lib, name, err, err_size, &missing)
    LOAD(instantiate, "fmi2Instantiate");
    LOAD(free_instance, "fmi2FreeInstance");
    LOAD(setup_experiment, "fmi2SetupExperiment");
    LOAD(enter_initialization, "fmi2EnterInitializationMode");
    LOAD(exit_initialization, "fmi2ExitInitializationMode");
    LOAD(terminate, "fmi2Terminate");
    LOAD(reset, "fmi2Reset");
    LOAD(get_real, "fmi2GetReal");
    LOAD(set_real, "fmi2SetReal");
    LOAD(set_integer, "fmi2SetInteger");
    LOAD(set_boolean, "fmi2SetBoolean");
    LOAD(enter_event_mode, "fmi2EnterEventMode");
    LOAD(new_discrete_states, "fmi2NewDiscreteStates");
    LOAD(enter_continuous_time_mode, "fmi2EnterContinuousTimeMode");
    LOAD(completed_integrator_step, "fmi2CompletedIntegratorStep");
    LOAD(set_time, "fmi2SetTime");
    LOAD(set_continuous_states, "fmi2SetContinuousStates");
    LOAD(get_derivatives, "fmi2GetDerivatives");
    LOAD(get_event_indicators, "fmi2GetEventIndicators");
    LOAD(get_continuous_states, "fmi2GetContinuousStates");
    LOAD(get_nominals, "fmi2GetNominalsOfContinuousStates");
#undef LOAD
    if (missing) {
        dlclose(lib);
        free(d);
        return NULL;
    }
    snprintf(d->identifier, sizeof d->identifier, "%s", identifier);
    snprintf(d->guid, sizeof d->guid, "%s", guid);
    snprintf(d->resource, sizeof d->resource, "%s", resource);
    d->callbacks.logger = logger;
    d->callbacks.allocateMemory = calloc;
    d->callbacks.freeMemory = free;
    d->callbacks.componentEnvironment = d;
    return d;
}

static void discard_instance(Driver *d) {
    if (d->comp) d->f.free_instance(d->comp);
    d->comp = NULL;
}

void ks_close(Driver *d) {
    if (!d) return;
    discard_instance(d);
    dlclose(d->lib);
    free(d);
}

/* ------------------------------------------------------------------ CVODE callbacks */

/* CVODE's states in the band solver's order to the FMU's, and the FMU's to CVODE's. */
static void to_fmu_order(const Driver *d, const double *y, double *x) {
    for (int k = 0; k < d->nx; k++) x[d->order[k]] = y[k];
}

static void to_solver_order(const Driver *d, const double *x, double *y) {
    for (int k = 0; k < d->nx; k++) y[k] = x[d->order[k]];
}

static int rhs_permuted(Driver *d, double t, const double *y, double *dx) {
    to_fmu_order(d, y, d->xp);
    if (d->f.set_time(d->comp, t) > fmi2Warning || d->f.set_continuous_states(d->comp, d->xp, d->nx) > fmi2Warning ||
        d->f.get_derivatives(d->comp, d->dxp, d->nx) > fmi2Warning) {
        d->callback_failed = 1;
        return -1;
    }
    to_solver_order(d, d->dxp, dx);
    return 0;
}

/* fmi2SetContinuousStates of CVODE's states, in the FMU's order. */
static fmi2Status set_states(Driver *d, const double *y) {
    if (!d->order) return d->f.set_continuous_states(d->comp, y, d->nx);
    to_fmu_order(d, y, d->xp);
    return d->f.set_continuous_states(d->comp, d->xp, d->nx);
}

/* fmi2GetContinuousStates (get = 0) or fmi2GetNominalsOfContinuousStates (get = 1) into CVODE's order. */
static fmi2Status get_states(Driver *d, double *y, int nominals) {
    double *into = d->order ? d->xp : y;
    fmi2Status s = nominals ? d->f.get_nominals(d->comp, into, d->nx) : d->f.get_continuous_states(d->comp, into, d->nx);
    if (d->order) to_solver_order(d, d->xp, y);
    return s;
}

static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *data) {
    Driver *d = (Driver *)data;
    double *dx = N_VGetArrayPointer(ydot);
    if (d->discrete) {
        dx[0] = 0.0;
        return 0;
    }
    if (d->order) return rhs_permuted(d, t, N_VGetArrayPointer(y), dx);
    if (d->f.set_time(d->comp, t) > fmi2Warning || d->f.set_continuous_states(d->comp, N_VGetArrayPointer(y), d->nx) > fmi2Warning ||
        d->f.get_derivatives(d->comp, dx, d->nx) > fmi2Warning) {
        d->callback_failed = 1;
        return -1;
    }
    return 0;
}

static int roots(sunrealtype t, N_Vector y, sunrealtype *z, void *data) {
    Driver *d = (Driver *)data;
    if (d->f.set_time(d->comp, t) > fmi2Warning) return -1;
    if (!d->discrete && set_states(d, N_VGetArrayPointer(y)) > fmi2Warning) return -1;
    return d->f.get_event_indicators(d->comp, z, d->nz) > fmi2Warning ? -1 : 0;
}

/* ------------------------------------------------------------------ one case */

typedef struct {
    SUNContext ctx;
    void *mem;
    N_Vector x, abstol;
    SUNMatrix a;
    SUNLinearSolver ls;
} Solver;

static void solver_free(Solver *s) {
    if (s->mem) CVodeFree(&s->mem);
    if (s->ls) SUNLinSolFree(s->ls);
    if (s->a) SUNMatDestroy(s->a);
    if (s->x) N_VDestroy(s->x);
    if (s->abstol) N_VDestroy(s->abstol);
    memset(s, 0, sizeof *s);
}

static void add_counts(void *mem, long *stats) {
    long n = 0;
    if (CVodeGetNumSteps(mem, &n) == 0) stats[KS_STAT_STEPS] += n;
    if (CVodeGetNumRhsEvals(mem, &n) == 0) stats[KS_STAT_RHS] += n;
    if (CVodeGetNumLinRhsEvals(mem, &n) == 0) stats[KS_STAT_RHS_JAC] += n;
    if (CVodeGetNumGEvals(mem, &n) == 0) stats[KS_STAT_ROOTS] += n;
}

/* Python's math.isclose with its default rel_tol = 1e-9 and abs_tol = 0. */
static int isclose(double a, double b) {
    if (a == b) return 1;
    return fabs(a - b) <= 1e-9 * fmax(fabs(a), fabs(b));
}

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The reason of a failed case as the lean loop words it: the model's logged errors, else its
 * warnings (stripped, each once, joined by " | "), else the loop's own message. */
static void failure_message(const Driver *d, const char *own, char *out, size_t size) {
    static const int levels[2] = {fmi2Error, fmi2Warning};
    for (int l = 0; l < 2; l++) {
        size_t used = 0;
        out[0] = 0;
        for (int i = 0; i < d->n_logs; i++) {
            if (d->log_status[i] < levels[l]) continue;
            const char *s = d->log_text[i];
            while (*s == ' ' || (*s >= '\t' && *s <= '\r')) s++;
            size_t n = strlen(s);
            while (n > 0 && (s[n - 1] == ' ' || (s[n - 1] >= '\t' && s[n - 1] <= '\r'))) n--;
            if (n == 0) continue;
            int seen = 0;
            for (int j = 0; j < i && !seen; j++) {
                if (d->log_status[j] < levels[l]) continue;
                const char *r = d->log_text[j];
                while (*r == ' ' || (*r >= '\t' && *r <= '\r')) r++;
                size_t m = strlen(r);
                while (m > 0 && (r[m - 1] == ' ' || (r[m - 1] >= '\t' && r[m - 1] <= '\r'))) m--;
                seen = m == n && strncmp(r, s, n) == 0;
            }
            if (seen) continue;
            int w = snprintf(out + used, size - used, "%s%.*s", used ? " | " : "", (int)n, s);
            if (w > 0) used = used + (size_t)w < size ? used + (size_t)w : size - 1;
        }
        if (used) return;
    }
    snprintf(out, size, "%s", own);
}

/* numpy's pairwise summation of a contiguous float64 array (numpy.sum), to the bit. */
static double pairwise_sum(const double *a, long n) {
    if (n < 8) {
        double res = 0.0;
        for (long i = 0; i < n; i++) res += a[i];
        return res;
    }
    if (n <= 128) {
        double r[8];
        long i;
        for (int j = 0; j < 8; j++) r[j] = a[j];
        for (i = 8; i < n - (n % 8); i += 8)
            for (int j = 0; j < 8; j++) r[j] += a[i + j];
        double res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
        for (; i < n; i++) res += a[i];
        return res;
    }
    long n2 = n / 2;
    n2 -= n2 % 8;
    return pairwise_sum(a, n2) + pairwise_sum(a + n2, n - n2);
}

/* kaplantools.sweep.runners.simpson of y[k * stride] over t, term for term; work holds n/2 terms. */
static double simpson(const double *y, long stride, const double *t, long points, double *work) {
    long n = points - 1;
    if (n < 1) return 0.0;
    if (n == 1) return 0.5 * (t[1] - t[0]) * (y[0] + y[stride]);
    long m = n - n % 2;
    for (long j = 0; j < m; j += 2) {
        double h0 = t[j + 1] - t[j], h1 = t[j + 2] - t[j + 1];
        double y0 = y[j * stride], y1 = y[(j + 1) * stride], y2 = y[(j + 2) * stride];
        double s = h0 + h1;
        work[j / 2] = s / 6.0 * ((2.0 - h1 / h0) * y0 + s * s / (h0 * h1) * y1 + (2.0 - h0 / h1) * y2);
    }
    double total = pairwise_sum(work, m / 2);
    if (n % 2) {
        double a = t[n - 1] - t[n - 2], b = t[n] - t[n - 1];
        total += y[n * stride] * (2 * b * b + 3 * a * b) / (6 * (a + b)) + y[(n - 1) * stride] * (b * b + 3 * a * b) / (6 * a) -
                 y[(n - 2) * stride] * pow(b, 3) / (6 * a * (a + b));
    }
    return total;
}

static int set_values(Driver *d, const Chunk *ch, int i, int phase) {
    for (int j = 0; j < ch->n_names; j++) {
        if (ch->phase[j] != phase || !ch->given[(size_t)i * ch->n_names + j]) continue;
        double v = ch->values[(size_t)i * ch->n_names + j];
        fmi2Status s;
        if (ch->types[j] == KS_TYPE_REAL) {
            s = d->f.set_real(d->comp, &ch->refs[j], 1, &v);
        } else {
            int k = ch->types[j] == KS_TYPE_BOOLEAN ? v != 0.0 : (int)v;
            s = ch->types[j] == KS_TYPE_BOOLEAN ? d->f.set_boolean(d->comp, &ch->refs[j], 1, &k)
                                                : d->f.set_integer(d->comp, &ch->refs[j], 1, &k);
        }
        if (s > fmi2Warning) return 1;
    }
    return 0;
}

/* fmi2NewDiscreteStates until converged: -1 on an FMI error, 1 when the model asks to terminate. */
static int event_iteration(Driver *d, int *next_defined, double *next_time) {
    fmi2EventInfo info;
    for (;;) {
        memset(&info, 0, sizeof info);
        if (d->f.new_discrete_states(d->comp, &info) > fmi2Warning) return -1;
        if (info.terminateSimulation) return 1;
        if (!info.newDiscreteStatesNeeded) break;
    }
    *next_defined = info.nextEventTimeDefined;
    *next_time = info.nextEventTime;
    return 0;
}

#define FAIL(...)                                       \
    do {                                                \
        snprintf(own, sizeof own, __VA_ARGS__);         \
        goto failed;                                    \
    } while (0)

static int run_case(Driver *d, const Chunk *ch, int i, double *values, double *work, SUNContext ctx) {
    char own[2 * KS_LOG_TEXT];
    char *message = ch->messages + (size_t)i * ch->message_size;
    long *stats = ch->stats + (size_t)i * KS_N_STATS;
    const int n_out = ch->n_out;
    Solver s = {0};
    double started = ch->time_limit > 0 ? now() : 0.0;
    memset(stats, 0, KS_N_STATS * sizeof *stats);
    d->n_logs = 0;
    d->cv_error = 0;
    d->callback_failed = 0;
    message[0] = 0;

    if (!d->comp) {
        d->comp = d->f.instantiate(d->identifier, 0 /* fmi2ModelExchange */, d->guid, d->resource, &d->callbacks, 0, 0);
        if (!d->comp) FAIL("fmi2Instantiate failed");
    } else if (d->f.reset(d->comp) > fmi2Warning) {
        FAIL("fmi2Reset failed");
    }
    /* The lean loop's call: the tolerance reaches the FMU (its block convergence checks derive theirs from it). */
    if (d->f.setup_experiment(d->comp, 1, ch->rtol, 0.0, 1, ch->stop_time) > fmi2Warning) FAIL("fmi2SetupExperiment failed");
    if (set_values(d, ch, i, 1)) FAIL("setting the start values failed");
    if (d->f.enter_initialization(d->comp) > fmi2Warning) FAIL("fmi2EnterInitializationMode failed");
    if (set_values(d, ch, i, 2)) FAIL("setting the start values failed");
    if (d->f.exit_initialization(d->comp) > fmi2Warning) FAIL("fmi2ExitInitializationMode failed");
    if (ch->pending && ch->pending[i]) FAIL("%s", ch->pending[i]);
    int next_defined = 0;
    double next_event = 0.0;
    int ev = event_iteration(d, &next_defined, &next_event);
    if (ev < 0) FAIL("fmi2NewDiscreteStates failed");
    if (ev > 0) FAIL("the model requested termination during initialization");
    if (d->f.enter_continuous_time_mode(d->comp) > fmi2Warning) FAIL("fmi2EnterContinuousTimeMode failed");

    const int nx = d->discrete ? 1 : d->nx;
    s.ctx = ctx;
    s.x = N_VNew_Serial(nx, ctx);
    s.abstol = N_VNew_Serial(nx, ctx);
    if (!s.x || !s.abstol) FAIL("out of memory");
    double *x = N_VGetArrayPointer(s.x), *abstol = N_VGetArrayPointer(s.abstol);
    if (d->discrete) {
        x[0] = 1.0;
        abstol[0] = 1.0;
    } else if (get_states(d, x, 0) > fmi2Warning || get_states(d, abstol, 1) > fmi2Warning) {
        FAIL("reading the states failed");
    }
    for (int k = 0; k < nx; k++) abstol[k] *= ch->rtol;
    s.mem = CVodeCreate(CV_BDF, ctx);
    if (!s.mem || CVodeInit(s.mem, rhs, 0.0, s.x) || CVodeSVtolerances(s.mem, ch->rtol, s.abstol) ||
        CVodeRootInit(s.mem, d->nz, roots) || CVodeSetUserData(s.mem, d))
        FAIL("setting up CVODE failed");
    if (!d->discrete && ch->band_lower >= 0) {
        /* CVODE's band difference quotients (no Jacobian function): ml + mu + 1 right-hand sides. */
        s.a = SUNBandMatrix(nx, ch->band_upper, ch->band_lower, ctx);
        s.ls = s.a ? SUNLinSol_Band(s.x, s.a, ctx) : NULL;
    } else {
        s.a = SUNDenseMatrix(nx, nx, ctx);
        s.ls = s.a ? SUNLinSol_Dense(s.x, s.a, ctx) : NULL;
    }
    if (!s.ls || CVodeSetLinearSolver(s.mem, s.ls, s.a) || CVodeSetMaxStep(s.mem, ch->stop_time / 50.0) ||
        CVodeSetMaxNumSteps(s.mem, 500) || CVodeSetNoInactiveRootWarn(s.mem))
        FAIL("setting up CVODE failed");

    if (d->f.get_real(d->comp, ch->out_refs, n_out, values) > fmi2Warning) FAIL("fmi2GetReal failed");
    double t = 0.0;
    for (int k = 1; k < ch->n_grid; k++) {
        double target = ch->grid[k];
        for (;;) {
            if (ch->time_limit > 0 && now() - started > ch->time_limit)
                FAIL("time limit of %g s exceeded at t = %.6g s", ch->time_limit, t);
            double t_next = target;
            if (next_defined && next_event < t_next && !isclose(next_event, t_next)) t_next = next_event;
            sunrealtype t_ret = 0.0;
            int flag = CVode(s.mem, t_next, s.x, &t_ret, CV_NORMAL);
            if (flag < 0) {
                if (d->cv_error) FAIL("%s", d->cv_text);
                FAIL("CVode failed with flag %d", flag);
            }
            t = t_ret;
            if (!d->discrete && set_states(d, x) > fmi2Warning) FAIL("fmi2SetContinuousStates failed");
            if (d->f.set_time(d->comp, t) > fmi2Warning) FAIL("fmi2SetTime failed");
            int enter = 0, terminate = 0;
            fmi2Status cs = d->f.completed_integrator_step(d->comp, 1, &enter, &terminate);
            if (cs > fmi2Warning) FAIL("fmi2CompletedIntegratorStep failed with status %d", (int)cs);
            if (terminate) FAIL("the model requested termination at t = %.6g s", t);
            int time_event = next_defined && isclose(t, next_event);
            if (flag == CV_ROOT_RETURN || time_event || enter) {
                stats[KS_STAT_EVENTS]++;
                if (d->f.enter_event_mode(d->comp) > fmi2Warning) FAIL("fmi2EnterEventMode failed");
                ev = event_iteration(d, &next_defined, &next_event);
                if (ev < 0) FAIL("fmi2NewDiscreteStates failed");
                if (ev > 0) FAIL("the model requested termination at t = %.6g s", t);
                if (d->f.enter_continuous_time_mode(d->comp) > fmi2Warning) FAIL("fmi2EnterContinuousTimeMode failed");
                /* Restart from the FMU's states (the nominals are fixed, so the tolerances stay). */
                if (!d->discrete && get_states(d, x, 0) > fmi2Warning) FAIL("reading the states failed");
                add_counts(s.mem, stats);
                CVodeReInit(s.mem, t, s.x);
            }
            if (isclose(t, target) || t >= target) break;
        }
        if (d->f.get_real(d->comp, ch->out_refs, n_out, values + (size_t)k * n_out) > fmi2Warning) FAIL("fmi2GetReal failed");
    }
    d->f.terminate(d->comp);
    add_counts(s.mem, stats);
    solver_free(&s);

    /* Summaries; a non-finite sample makes the case a failure (first output first, then first time). */
    double *summary = ch->summaries + (size_t)i * n_out * 5;
    for (int o = 0; o < n_out; o++) {
        for (int k = 0; k < ch->n_grid; k++) {
            double v = values[(size_t)k * n_out + o];
            if (!isfinite(v)) {
                ch->bad_point[2 * i] = o;
                ch->bad_point[2 * i + 1] = k;
                ch->bad_value[i] = v;
                return KS_NONFINITE;
            }
        }
    }
    for (int o = 0; o < n_out; o++) {
        const double *y = values + o;
        double lo = y[0], hi = y[0];
        for (int k = 1; k < ch->n_grid; k++) {
            double v = y[(size_t)k * n_out];
            lo = v < lo ? v : lo;
            hi = v > hi ? v : hi;
        }
        summary[5 * o + 0] = y[0];
        summary[5 * o + 1] = y[(size_t)(ch->n_grid - 1) * n_out];
        summary[5 * o + 2] = lo;
        summary[5 * o + 3] = hi;
        summary[5 * o + 4] = simpson(y, n_out, ch->grid, ch->n_grid, work);
    }
    return KS_OK;

failed:
    if (s.mem) add_counts(s.mem, stats);
    solver_free(&s);
    failure_message(d, own, message, (size_t)ch->message_size);
    /* FMI 2.0 leaves an instance that reported an error unusable: start the next case on a new one. */
    discard_instance(d);
    return KS_FAILED;
}

/* Runs every case of the chunk; returns 0, or -1 when the loop itself cannot start. */
int ks_run_chunk(Driver *d, int nx, int nz, Chunk *ch) {
    SUNContext ctx = NULL;
    if (SUNContext_Create(0, &ctx)) return -1;
    /* Only this loop's handler: SUNDIALS' default one would print every failed case to stderr. */
    SUNContext_ClearErrHandlers(ctx);
    SUNContext_PushErrHandler(ctx, error_handler, d);
    d->nx = nx;
    d->nz = nz;
    d->discrete = nx == 0;
    d->order = nx > 0 && ch->band_lower >= 0 ? ch->order : NULL;
    d->xp = d->order ? (double *)malloc(2 * (size_t)nx * sizeof(double)) : NULL;
    d->dxp = d->xp ? d->xp + nx : NULL;
    if (d->order && !d->xp) {
        SUNContext_Free(&ctx);
        return -1;
    }
    size_t own = ch->samples ? 0 : (size_t)ch->n_grid * ch->n_out;
    double *scratch = (double *)malloc((own + (size_t)ch->n_grid / 2 + 1) * sizeof(double));
    if (!scratch) {
        free(d->xp);
        d->xp = d->dxp = NULL;
        d->order = NULL;
        SUNContext_Free(&ctx);
        return -1;
    }
    double *work = scratch + own;
    for (int i = 0; i < ch->n_cases; i++) {
        double *values = ch->samples ? ch->samples + (size_t)i * ch->n_grid * ch->n_out : scratch;
        ch->status[i] = run_case(d, ch, i, values, work, ctx);
    }
    free(scratch);
    free(d->xp);
    d->xp = d->dxp = NULL;
    d->order = NULL;
    SUNContext_Free(&ctx);
    return 0;
}

/* Mean wall-clock cost [s] of one right-hand side (set time, set states, get derivatives), of one
 * evaluation of the event indicators and of one read of the outputs (every variable evaluated), at
 * the FMU's default initial point, over n calls each. */
int ks_time_calls(Driver *d, int nx, int nz, long n, double stop_time, const unsigned *out_refs, int n_out,
                  double *rhs_s, double *roots_s, double *outputs_s) {
    d->n_logs = 0;
    if (!d->comp) d->comp = d->f.instantiate(d->identifier, 0, d->guid, d->resource, &d->callbacks, 0, 0);
    else d->f.reset(d->comp);
    if (!d->comp) return -1;
    double x[64], dx[64], z[256];
    if (nx > 64 || nz > 256) return -1;
    if (d->f.setup_experiment(d->comp, 0, 0.0, 0.0, 1, stop_time) > fmi2Warning ||
        d->f.enter_initialization(d->comp) > fmi2Warning || d->f.exit_initialization(d->comp) > fmi2Warning ||
        d->f.enter_continuous_time_mode(d->comp) > fmi2Warning || d->f.get_continuous_states(d->comp, x, nx) > fmi2Warning) {
        discard_instance(d);
        return -1;
    }
    volatile double sink = 0.0;
    double t0 = now();
    for (long k = 0; k < n; k++) {
        /* A new time each call, so that no evaluation is skipped as unchanged. */
        d->f.set_time(d->comp, 1e-3 * (double)(k % 1000));
        d->f.set_continuous_states(d->comp, x, nx);
        d->f.get_derivatives(d->comp, dx, nx);
        sink += dx[0];
    }
    *rhs_s = (now() - t0) / (double)n;
    t0 = now();
    for (long k = 0; k < n; k++) {
        d->f.set_time(d->comp, 1e-3 * (double)(k % 1000));
        d->f.set_continuous_states(d->comp, x, nx);
        d->f.get_event_indicators(d->comp, z, nz);
        sink += nz ? z[0] : 0.0;
    }
    *roots_s = nz ? (now() - t0) / (double)n : 0.0;
    double y[256];
    if (n_out > 256) n_out = 256;
    t0 = now();
    for (long k = 0; k < n; k++) {
        d->f.set_time(d->comp, 1e-3 * (double)(k % 1000));
        d->f.set_continuous_states(d->comp, x, nx);
        d->f.get_real(d->comp, out_refs, n_out, y);
        sink += y[0];
    }
    *outputs_s = (now() - t0) / (double)n;
    d->f.terminate(d->comp);
    (void)sink;
    return 0;
}
