/* SPDX-License-Identifier: BSD-3-Clause. Copyright (c) 2026, the KaplanHydro authors (LICENSE).
 * Third-party notice: the fmi2 type and function declarations below follow the FMI 2.0 standard's C
 * headers (fmi2TypesPlatform.h, fmi2FunctionTypes.h), Copyright (C) 2008-2011 MODELISAR consortium and
 * 2012- the Modelica Association Project FMI, BSD 2-Clause licence.
 */
/* FMI 2.0 Model Exchange and Co-Simulation wrapper around CasADi-generated
 * model functions.  Co-Simulation integrates the Model Exchange equations with
 * an embedded Runge-Kutta method (Dormand-Prince 5(4)) or, for stiff models,
 * the Rosenbrock method RODAS3 (rosenbrock.inc), with error control, time events
 * and state-event location (see fmi2DoStep).
 *
 * model_data.h (generated per model) defines the sizes, the value-reference
 * layout, default values, message tables and includes the CasADi header.
 * All values live in one double array indexed by value reference.
 *
 * The generated run-time functions take as p the parameters followed by a cache:
 * the factors of the linear blocks whose matrix does not depend on time (blt.py).
 * The cache is a function of the parameters and of the few states and inputs those
 * matrices read (its key); params_for() recomputes it when either has changed since
 * it was computed, so that an evaluation never sees factors of another point.
 * After the cache comes the warm start: the last finite solution of the nonlinear
 * blocks, where their Newton iterations start (eval_model()).  It goes back to the
 * start values (warm0) when the parameters are computed and when an evaluation
 * from it fails, so that it depends on the call sequence only.
 *
 * Every evaluation also returns convergence measures of the blocks that can fail
 * (blt.py: the nonlinear blocks' scaled residual and Newton step, the linear
 * blocks' finiteness); a block that fails even from the start values makes the
 * FMI function return fmi2Error with a message naming the block, its equations,
 * the measures and the time (block_failure, see docs/solver-failures.md).  Every
 * other function that solves the blocks (event indicators, asserts, discrete
 * update, derivatives) is checked the same way at the point where it is called
 * (blocks_solve_at), and the start problem with the same tolerance (solve_start).
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model_data.h"

#ifndef DEFAULT_TOLERANCE
#define DEFAULT_TOLERANCE 1e-6
#endif

#define ND1 (N_DISCRETE > 0 ? N_DISCRETE : 1)
#define NC1 (N_CONDITIONS > 0 ? N_CONDITIONS : 1)
#define NCLK1 (N_CLOCKS > 0 ? N_CLOCKS : 1)
#define NX1 (N_STATES > 0 ? N_STATES : 1)
#define NT1 (N_TERMINATES > 0 ? N_TERMINATES : 1)
#define OFF_WARM (N_PARAMETERS + N_CACHE)
#define NP_EXT1 (OFF_WARM + N_WARM > 0 ? OFF_WARM + N_WARM : 1)
#define NW1 (N_WARM > 0 ? N_WARM : 1)
#define NCHK1 (N_CHECKS > 0 ? N_CHECKS * CHECK_WIDTH : 1)
#define N_CACHE_KEY (N_CACHE_KEY_X + N_CACHE_KEY_U)
#define NKEY1 (N_CACHE_KEY > 0 ? N_CACHE_KEY : 1)
/* Event iterations (pre := current) allowed at one instant before giving up. */
#define MAX_EVENT_ITERATIONS 1000

#if defined(_WIN32)
#define FMI2_EXPORT __declspec(dllexport)
#else
#define FMI2_EXPORT __attribute__((visibility("default")))
#endif

typedef void *fmi2Component;
typedef void *fmi2ComponentEnvironment;
typedef void *fmi2FMUstate;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char *fmi2String;
typedef char fmi2Byte;

#define fmi2True 1
#define fmi2False 0

typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef enum { fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime, fmi2Terminated } fmi2StatusKind;

typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
typedef void *(*fmi2CallbackAllocateMemory)(size_t, size_t);
typedef void (*fmi2CallbackFreeMemory)(void *);
typedef void (*fmi2StepFinished)(fmi2ComponentEnvironment, fmi2Status);

typedef struct {
    const fmi2CallbackLogger logger;
    const fmi2CallbackAllocateMemory allocateMemory;
    const fmi2CallbackFreeMemory freeMemory;
    const fmi2StepFinished stepFinished;
    const fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

typedef struct {
    fmi2Boolean newDiscreteStatesNeeded;
    fmi2Boolean terminateSimulation;
    fmi2Boolean nominalsOfContinuousStatesChanged;
    fmi2Boolean valuesOfContinuousStatesChanged;
    fmi2Boolean nextEventTimeDefined;
    fmi2Real nextEventTime;
} fmi2EventInfo;

typedef enum { MODE_INSTANTIATED, MODE_INIT, MODE_EVENT, MODE_CONTINUOUS, MODE_TERMINATED, MODE_ERROR } Mode;

/* Integer parameter of Co-Simulation after the model's own values: which integrator fmi2DoStep uses. */
#define VR_CS_INTEGRATOR N_VALUES
/* CS_IMPLICIT_DENSE: RODAS3 with the dense LU of the exact Jacobian on every step, the reference
 * of its band form (rosenbrock.inc). */
enum { CS_AUTO = 0, CS_EXPLICIT = 1, CS_IMPLICIT = 2, CS_IMPLICIT_DENSE = 3 };

typedef struct {
    char *name;
    fmi2CallbackLogger logger;
    fmi2ComponentEnvironment env;
    int logging;
    Mode mode;
    double time;
    double v[N_VALUES + 1]; /* the last one: VR_CS_INTEGRATOR */
    int state_given[N_STATES > 0 ? N_STATES : 1];
    int params_dirty;
    int values_dirty;
    /* The p argument of the run-time functions: v's parameter section, then the cache of the
     * factors, valid (cache_valid) for those parameters and the key values in cache_key, then
     * the warm start of the nonlinear blocks (OFF_WARM); warm0: their start values. */
    double p[NP_EXT1];
    double warm0[NW1];
    double cache_key[NKEY1];
    int cache_valid;
    double seen_key[NKEY1]; /* the key of the last evaluation that the cache did not hold */
    int seen_valid;
    /* CasADi work memory, sized for the largest generated function. */
    const casadi_real **arg;
    casadi_real **res;
    casadi_int *iw;
    casadi_real *w;
    double assert_failed[N_ASSERTS > 0 ? N_ASSERTS : 1];
    double assert_values[N_ASSERT_VALUES > 0 ? N_ASSERT_VALUES : 1];
    int warned[N_ASSERTS > 0 ? N_ASSERTS : 1];
    /* Co-Simulation */
    fmi2Type type;
    double rtol;      /* relative tolerance of the internal integrator */
    double h_next;    /* proposed internal step size, 0: choose one */
    double scratch_other[N_OTHER > 0 ? N_OTHER : 1];
    /* Discrete behaviour (see discrete.py): pre() of the discrete variables and of the
     * when-conditions, sample clocks, initial(). */
    double pre_d[ND1];
    int d_given[ND1];
    double cond_pre[NC1];
    double ticks[NCLK1];
    long tick_index[NCLK1];
    double init_flag;
    int instant_open;
    int instant_states_changed;
    double terminate_fired[NT1];
    int terminated; /* a terminate() fired: the simulation is over */
    int cs_implicit;  /* the integrator in use: 0 explicit, 1 Rosenbrock */
    int stiff_count;  /* consecutive evidence for switching (auto mode) */
    int calm_count;
    int probe_accepted, probe_rejected; /* explicit steps since the last probe (auto mode) */
    void *ros_work;   /* RosenbrockWork */
    /* Statistics since instantiation or reset, logged by fmi2Terminate (category logStatistics). */
    long n_steps, n_rejected, n_rhs, n_jac, n_lu, n_switches;
    long n_factor; /* computations of the cache */
    long n_restarts; /* evaluations repeated from the nonlinear blocks' start values */
    /* The last block that failed to solve (block_failure): which, its measures, where. */
    int fail_block;
    double fail_residual, fail_step, fail_time, fail_tolerance;
    int cs_unsolved; /* a trial point of the current Co-Simulation step had a block that did not solve */
    int warm_here;   /* the warm start is the checked solution at (time, v) (eval_here) */
} Instance;

static size_t ros_work_size(void); /* rosenbrock.inc */

static void log_message(Instance *c, fmi2Status status, const char *category, const char *text) {
    char buf[4200];
    size_t j = 0;
    if (!c->logger) return;
    /* The logger treats the message as a printf format: escape '%'. */
    for (size_t i = 0; text[i] && j + 2 < sizeof(buf); i++) {
        if (text[i] == '%') buf[j++] = '%';
        buf[j++] = text[i];
    }
    buf[j] = 0;
    c->logger(c->env, c->name, status, category, buf);
}

static int call_fn(Instance *c, int (*fn)(const casadi_real **, casadi_real **, casadi_int *, casadi_real *, int),
                   const double **in, int n_in, double **out, int n_out) {
    for (int i = 0; i < n_in; i++) c->arg[i] = in[i];
    for (int i = 0; i < n_out; i++) c->res[i] = out[i];
    /* Outputs the caller does not ask for are not written (generated code skips NULL results). */
    for (int i = n_out; i < MAX_RES; i++) c->res[i] = NULL;
    return fn(c->arg, c->res, c->iw, c->w, 0);
}

static fmi2Status compute_parameters(Instance *c) {
    double p_ind[N_INDEPENDENT > 0 ? N_INDEPENDENT : 1];
    for (int k = 0; k < N_INDEPENDENT; k++) p_ind[k] = c->v[OFF_PARAM + INDEPENDENT[k]];
    const double *in[1] = {p_ind};
    double *out[2] = {&c->v[OFF_PARAM], c->warm0};
    if (call_fn(c, FN_PARAM, in, 1, out, 2)) return fmi2Error;
    memcpy(c->p, &c->v[OFF_PARAM], N_PARAMETERS * sizeof(double));
    c->cache_valid = c->seen_valid = 0; /* factors of the old parameters */
    memcpy(&c->p[OFF_WARM], c->warm0, N_WARM * sizeof(double)); /* a solution for the old ones */
    c->warm_here = 0;
    return fmi2OK;
}

#if N_CACHE > 0
/* The key of the cache at state x with the current inputs: the states and inputs its matrices read. */
static void cache_key_at(Instance *c, const double *x, double *key) {
    for (int k = 0; k < N_CACHE_KEY_X; k++) key[k] = x[CACHE_KEY_X[k]];
    for (int k = 0; k < N_CACHE_KEY_U; k++) key[N_CACHE_KEY_X + k] = c->v[OFF_INPUT + CACHE_KEY_U[k]];
}

/* Keys are compared bit for bit, so that equal points always get equal factors. */
static int cache_holds(Instance *c, const double *key) {
    return c->cache_valid && memcmp(key, c->cache_key, N_CACHE_KEY * sizeof(double)) == 0;
}

/* A failed computation leaves NaN factors, which make the evaluation fail as "not finite". */
static void refactor(Instance *c, double t, const double *x, const double *key) {
    const double *in[4] = {&t, x, &c->v[OFF_INPUT], c->p};
    double *out[1] = {&c->p[N_PARAMETERS]};
    c->n_factor++;
    if (call_fn(c, FN_FACTOR, in, 4, out, 1)) {
        for (int k = 0; k < N_CACHE; k++) c->p[N_PARAMETERS + k] = NAN;
        c->cache_valid = 0;
        return;
    }
    memcpy(c->cache_key, key, N_CACHE_KEY * sizeof(double));
    c->cache_valid = 1;
}
#endif

/* The p argument of a run-time function evaluated at (t, x) with the current inputs: the
 * parameters and the cache, recomputed first if its key or the parameters changed. */
static const double *params_for(Instance *c, double t, const double *x) {
#if N_CACHE > 0
    double key[NKEY1];
    cache_key_at(c, x, key);
    if (!cache_holds(c, key)) refactor(c, t, x, key);
#else
    (void)t;
    (void)x;
#endif
    return c->p;
}

/* p of the derivative functions: with a key they factorise on their own (codegen.py) and ignore
 * the cache, which then need not be brought up to date for them. */
static const double *params_for_derivatives(Instance *c, double t, const double *x) {
#if N_CACHE_KEY > 0
    (void)t;
    (void)x;
    return c->p;
#else
    return params_for(c, t, x);
#endif
}

#if N_WARM > 0
static int all_finite(const double *a, int n) {
    for (int k = 0; k < n; k++)
        if (!isfinite(a[k])) return 0;
    return 1;
}
#endif

/* Tolerance of the blocks' convergence measures (blt.py, _newton_check): the experiment's relative
 * tolerance, the one the integrators apply to the states with the same weights 1 + |value|, so that
 * an accepted algebraic solution is at most as wrong as one step of the integration is allowed to be.
 * It is bounded below by 1e-10: a converged Newton iteration ends at ~1e-16 times the block's
 * condition number, which must not count as a failure in a block conditioned up to 1e6 run at a
 * tighter tolerance (docs/solver-failures.md). */
static double solve_tolerance(const Instance *c) { return fmax(c->rtol, 1e-10); }

/* The first checked block whose measures fail at time t (recorded in c), or -1. */
static int block_failure(Instance *c, const double *chk, double t) {
    const double tol = solve_tolerance(c);
    for (int b = 0; b < N_CHECKS; b++) {
        const double r = chk[CHECK_WIDTH * b], s = chk[CHECK_WIDTH * b + 1];
        /* Nonlinear: residual within the tolerance, and so the step where the Jacobian is regular. */
        const int failed = CHECK_IS_NEWTON[b] ? !(r <= tol) || (isfinite(s) && s > tol) : !isfinite(r);
        if (failed) {
            c->fail_block = b;
            c->fail_residual = r;
            c->fail_step = s;
            c->fail_time = t;
            c->fail_tolerance = tol;
            return b;
        }
    }
    return -1;
}

/* The message of the last block failure, after "prefix". */
static void format_solve_failure(const Instance *c, const char *prefix, char *msg, size_t size) {
#if N_CHECKS > 0
    const int b = c->fail_block;
    if (CHECK_IS_NEWTON[b])
        snprintf(msg, size,
                 "%ssolving the nonlinear %s did not converge at t = %.17g, also when restarted from the start "
                 "values: scaled residual %.3g, scaled Newton step %.3g (tolerance %.3g)",
                 prefix, CHECK_TEXT[b], c->fail_time, c->fail_residual, c->fail_step, c->fail_tolerance);
    else
        snprintf(msg, size,
                 "%sthe linear %s has no finite solution at t = %.17g (its matrix is singular or its inputs are not "
                 "finite)",
                 prefix, CHECK_TEXT[b], c->fail_time);
#else
    snprintf(msg, size, "%sa block did not solve", prefix);
#endif
}

static void log_solve_failure(Instance *c) {
    char msg[4096];
    format_solve_failure(c, "", msg, sizeof msg);
    log_message(c, fmi2Error, "logStatusError", msg);
}

/* FN_EVAL at (t, x) with the current inputs; w may be NULL (derivatives only).
 * Returns 0 on success, 1 when the generated function fails, EVAL_UNSOLVED when a block does not
 * solve (recorded by block_failure; the caller decides whether that is final and logs it).
 *
 * A key that the cache does not hold is factorised only when two consecutive evaluations ask
 * for it: a key that moves on every call (blades that follow a command, the difference-quotient
 * Jacobian's perturbation of the blade angle) would otherwise pay a factorisation with |V| + 1
 * right-hand sides per call.  Until then FN_EVAL_DIRECT solves those blocks by QR on the spot.
 *
 * Newton in the nonlinear blocks starts from their last finite solution, which this call then
 * replaces.  If that start fails (derivatives or solution not finite: a jump of the states, an
 * event, a solution branch that ended; or a block that did not converge), the evaluation is
 * repeated once from the start values. */
#define EVAL_UNSOLVED 2
static int eval_model(Instance *c, double t, const double *x, double *xdot, double *w) {
    double z[NW1], chk[NCHK1];
    c->warm_here = 0;
    int (*fn)(const casadi_real **, casadi_real **, casadi_int *, casadi_real *, int) = FN_EVAL;
#if N_CACHE > 0
    double key[NKEY1];
    cache_key_at(c, x, key);
    if (!cache_holds(c, key)) {
        if (N_CACHE_KEY == 0 || (c->seen_valid && memcmp(key, c->seen_key, N_CACHE_KEY * sizeof(double)) == 0)) {
            refactor(c, t, x, key);
        } else {
            memcpy(c->seen_key, key, N_CACHE_KEY * sizeof(double));
            c->seen_valid = 1;
            fn = FN_EVAL_DIRECT;
        }
    }
#endif
    const double *in[4] = {&t, x, &c->v[OFF_INPUT], c->p};
    double *out[4] = {xdot, w, z, chk};
    if (call_fn(c, fn, in, 4, out, 4)) return 1;
    int unsolved = block_failure(c, chk, t) >= 0;
#if N_WARM > 0
    if (unsolved || !all_finite(xdot, N_STATES) || !all_finite(z, N_WARM)) {
        c->n_restarts++;
        memcpy(&c->p[OFF_WARM], c->warm0, N_WARM * sizeof(double));
        if (call_fn(c, fn, in, 4, out, 4)) return 1;
        unsolved = block_failure(c, chk, t) >= 0;
    }
    if (!unsolved && all_finite(z, N_WARM)) memcpy(&c->p[OFF_WARM], z, N_WARM * sizeof(double));
#endif
    return unsolved ? EVAL_UNSOLVED : 0;
}

/* Whether the blocks solve at (t, x) with inputs u from the current warm start, before a function other
 * than FN_EVAL solves them there (FN_ASSERT, FN_UPDATE, FN_DD, FN_JAC): FN_CHECKS evaluates the same
 * solves from the same start, so that function then computes on the iterates checked here.  As in
 * eval_model, a failure is retried once from the start values (which the function then starts from
 * too).  derivatives: the blocks of the derivative functions (FN_DCHECKS: the plain model's where they
 * solve on it).  0, 1 when the generated function fails, or EVAL_UNSOLVED (recorded by block_failure). */
static int blocks_solve_at(Instance *c, int derivatives, double t, const double *x, const double *u) {
#if N_CHECKS > 0
    double chk[NCHK1];
    const double *in[4] = {&t, x, u, derivatives ? params_for_derivatives(c, t, x) : params_for(c, t, x)};
    double *out[1] = {chk};
    if (call_fn(c, derivatives ? FN_DCHECKS : FN_CHECKS, in, 4, out, 1)) return 1;
    if (block_failure(c, chk, t) < 0) return 0;
#if N_WARM > 0
    c->n_restarts++;
    c->warm_here = 0;
    memcpy(&c->p[OFF_WARM], c->warm0, N_WARM * sizeof(double));
    if (call_fn(c, derivatives ? FN_DCHECKS : FN_CHECKS, in, 4, out, 1)) return 1;
    if (block_failure(c, chk, t) < 0) return 0;
#endif
    return EVAL_UNSOLVED;
#else
    (void)c;
    (void)derivatives;
    (void)t;
    (void)x;
    (void)u;
    return 0;
#endif
}

/* FN_EVENTS at (t, x) with the current inputs: the indicators and the measures of the blocks they
 * were computed on (one graph), retried once from the start values.  0, 1 or EVAL_UNSOLVED. */
static int events_at(Instance *c, double t, const double *x, double *z) {
    double chk[NCHK1];
    const double *in[4] = {&t, x, &c->v[OFF_INPUT], params_for(c, t, x)};
    double *out[2] = {z, chk};
    if (call_fn(c, FN_EVENTS, in, 4, out, 2)) return 1;
    if (block_failure(c, chk, t) < 0) return 0;
#if N_WARM > 0
    c->n_restarts++;
    c->warm_here = 0;
    memcpy(&c->p[OFF_WARM], c->warm0, N_WARM * sizeof(double));
    if (call_fn(c, FN_EVENTS, in, 4, out, 2)) return 1;
    if (block_failure(c, chk, t) < 0) return 0;
#endif
    return EVAL_UNSOLVED;
}

/* The initialisation problem (initial equations, fixed start values; see
 * initialization.py), solved by the generated Newton iteration.  It returns the
 * measures of the run-time blocks for the whole start problem: every equation's
 * scaled residual and every unknown's scaled Newton step, judged with the blocks'
 * tolerance (solve_tolerance).  A start that did not converge is an error naming
 * the equation with the largest residual and the unknown with the largest step. */
static fmi2Status solve_start(Instance *c) {
    double x0[N_STATES > 0 ? N_STATES : 1], p_free[N_FREE > 0 ? N_FREE : 1], r[N_INIT_EQ > 0 ? N_INIT_EQ : 1];
    double step[N_INIT_UNKNOWNS > 0 ? N_INIT_UNKNOWNS : 1];
    const double *in[3] = {&c->time, &c->v[OFF_INPUT], &c->v[OFF_PARAM]};
    double *out[4] = {x0, p_free, r, step};
    if (call_fn(c, FN_START, in, 3, out, 4)) return fmi2Error;
    int worst = -1, worst_step = -1;
    double largest = 0.0, largest_step = 0.0;
    for (int i = 0; i < N_INIT_EQ; i++) {
        if (isnan(r[i])) {
            worst = i;
            largest = NAN;
            break;
        }
        if (fabs(r[i]) > largest || worst < 0) {
            largest = fabs(r[i]);
            worst = i;
        }
    }
    /* A step that is not finite (a Jacobian singular at the result) leaves the residual to decide. */
    for (int j = 0; j < N_INIT_UNKNOWNS; j++) {
        if (isfinite(step[j]) && (worst_step < 0 || step[j] > largest_step)) {
            largest_step = step[j];
            worst_step = j;
        }
    }
    const double tol = solve_tolerance(c);
    if ((worst >= 0 && !(largest <= tol)) || (worst_step >= 0 && largest_step > tol)) {
        char msg[2048];
        snprintf(msg, sizeof msg,
                 "the initialization did not converge: largest scaled residual %.3g in %s; largest scaled Newton "
                 "step %.3g in %s (tolerance %.3g)",
                 largest, worst >= 0 ? INIT_EQ_TEXT[worst] : "-", largest_step,
                 worst_step >= 0 ? INIT_UNKNOWN_TEXT[worst_step] : "-", tol);
        log_message(c, fmi2Error, "logStatusError", msg);
        return fmi2Error;
    }
    for (int k = 0; k < N_STATES; k++)
        if (!c->state_given[k]) c->v[k] = x0[k];
    if (N_FREE > 0) {
        /* fixed=false parameters, then the parameters bound to them. */
        for (int k = 0; k < N_FREE; k++) c->v[OFF_PARAM + FREE_PARAM[k]] = p_free[k];
        if (compute_parameters(c) != fmi2OK) return fmi2Error;
    }
    return fmi2OK;
}

static void format_part(const MessagePart *part, const double *values, char *out, size_t size);

/* Before the start is solved: the asserts of parameters alone (FN_PASSERT), then no parameter may
 * be NaN (a NaN parameter that no assert reads would otherwise surface as a residual of the start
 * problem in some unrelated equation).  Infinite values stay allowed: limits use them. */
static fmi2Status check_parameters(Instance *c) {
#if N_ASSERTS > 0
    double failed[N_ASSERTS], values[N_ASSERT_VALUES > 0 ? N_ASSERT_VALUES : 1];
    const double *in[1] = {&c->v[OFF_PARAM]};
    double *out[2] = {failed, values};
    if (call_fn(c, FN_PASSERT, in, 1, out, 2)) return fmi2Error;
    for (int a = 0; a < N_ASSERTS; a++) {
        if (failed[a] == 0.0 || ASSERT_IS_WARNING[a]) continue;
        char msg[2048];
        size_t used = 0;
        msg[0] = 0;
        for (int k = ASSERT_PART_START[a]; k < ASSERT_PART_START[a + 1]; k++) {
            format_part(&MESSAGE_PARTS[k], values, msg + used, sizeof msg - used);
            used = strlen(msg);
        }
        log_message(c, fmi2Error, "logAssert", msg);
        return fmi2Error;
    }
#endif
    for (int k = 0; k < N_PARAMETERS; k++) {
        if (isnan(c->v[OFF_PARAM + k])) {
            char msg[512];
            snprintf(msg, sizeof msg, "parameter %s is NaN (not a number): give it a value", PARAMETER_NAMES[k]);
            log_message(c, fmi2Error, "logStatusError", msg);
            return fmi2Error;
        }
    }
    return fmi2OK;
}

static fmi2Status update_parameters(Instance *c) {
    if (!c->params_dirty) return fmi2OK;
    if (compute_parameters(c) != fmi2OK) return fmi2Error;
    if (check_parameters(c) != fmi2OK) {
        c->mode = MODE_ERROR;
        return fmi2Error;
    }
    if (c->mode == MODE_INSTANTIATED || c->mode == MODE_INIT) {
        /* The discrete start values are known inputs of the start problem: set them first. */
        if (N_DISCRETE > 0) {
            double d0[ND1];
            const double *in3[1] = {&c->v[OFF_PARAM]};
            double *out3[1] = {d0};
            if (call_fn(c, FN_DSTART, in3, 1, out3, 1)) return fmi2Error;
            for (int k = 0; k < N_DISCRETE; k++)
                if (!c->d_given[k]) c->v[OFF_DISCRETE + k] = d0[k];
        }
        if (solve_start(c) != fmi2OK) return fmi2Error;
    }
    c->params_dirty = 0;
    c->values_dirty = 1;
    return fmi2OK;
}

/* An evaluation at the FMU's own time and states: a block that does not solve there is final. */
static fmi2Status eval_here(Instance *c, double *w) {
    const int r = eval_model(c, c->time, &c->v[0], &c->v[OFF_DER], w);
    if (r == EVAL_UNSOLVED) log_solve_failure(c);
    c->warm_here = r == 0;
    return r ? fmi2Error : fmi2OK;
}

/* blocks_solve_at at the FMU's own time and states, failures logged: 0 when the blocks solve. */
static int blocks_solve_here(Instance *c, int derivatives) {
    /* Just evaluated here: the warm start is that checked solution, from which Newton does not move. */
    if (!derivatives && c->warm_here) return 0;
    const int r = blocks_solve_at(c, derivatives, c->time, &c->v[0], &c->v[OFF_INPUT]);
    if (r == EVAL_UNSOLVED) log_solve_failure(c);
    return r;
}

static fmi2Status update_values(Instance *c) {
    if (update_parameters(c) != fmi2OK) return fmi2Error;
    if (!c->values_dirty) return fmi2OK;
    if (eval_here(c, &c->v[OFF_OTHER]) != fmi2OK) return fmi2Error;
    c->values_dirty = 0;
    return fmi2OK;
}

/* The derivatives alone, for the integrator's right-hand-side calls: the other variables are not
 * written (the generated code skips what only they need) and stay to be computed on the next read. */
static fmi2Status update_derivatives(Instance *c) {
    if (update_parameters(c) != fmi2OK) return fmi2Error;
    if (!c->values_dirty) return fmi2OK;
    return eval_here(c, NULL);
}

static void format_part(const MessagePart *part, const double *values, char *out, size_t size) {
    char num[256];
    double value = part->value_index >= 0 ? values[part->value_index] : 0.0;
    switch (part->kind) {
    case PART_TEXT:
        snprintf(out, size, "%s", part->text);
        return;
    case PART_INTEGER:
        snprintf(num, sizeof num, "%lld", (long long)llround(value));
        break;
    case PART_BOOLEAN:
        snprintf(num, sizeof num, "%s", value != 0.0 ? "true" : "false");
        break;
    default:
        if (part->text) {
            char fmt[64];
            snprintf(fmt, sizeof fmt, "%%%s", part->text);
            snprintf(num, sizeof num, fmt, value);
        } else {
            snprintf(num, sizeof num, "%.*g", part->digits, value);
        }
    }
    if (part->min_length > 0)
        snprintf(out, size, part->left_justified ? "%-*s" : "%*s", part->min_length, num);
    else
        snprintf(out, size, "%s", num);
}

static fmi2Status check_asserts(Instance *c) {
    if (N_ASSERTS == 0) return fmi2OK;
    if (update_values(c) != fmi2OK) return fmi2Error;
    if (blocks_solve_here(c, 0)) {
        c->mode = MODE_ERROR;
        return fmi2Error;
    }
    const double *in[4] = {&c->time, &c->v[0], &c->v[OFF_INPUT], params_for(c, c->time, &c->v[0])};
    double *out[2] = {c->assert_failed, c->assert_values};
    if (call_fn(c, FN_ASSERT, in, 4, out, 2)) return fmi2Error;
    fmi2Status status = fmi2OK;
    for (int a = 0; a < N_ASSERTS; a++) {
        if (c->assert_failed[a] == 0.0) {
            c->warned[a] = 0;
            continue;
        }
        /* A warning is reported when its condition starts to fail, not on every step. */
        if (ASSERT_IS_WARNING[a] && c->warned[a]) continue;
        char msg[2048];
        size_t used = 0;
        msg[0] = 0;
        for (int k = ASSERT_PART_START[a]; k < ASSERT_PART_START[a + 1]; k++) {
            format_part(&MESSAGE_PARTS[k], c->assert_values, msg + used, sizeof msg - used);
            used = strlen(msg);
        }
        if (ASSERT_IS_WARNING[a]) {
            c->warned[a] = 1;
            log_message(c, fmi2Warning, "logAssert", msg);
            if (status < fmi2Warning) status = fmi2Warning;
        } else {
            log_message(c, fmi2Error, "logAssert", msg);
            status = fmi2Error;
        }
    }
    if (status == fmi2Error) c->mode = MODE_ERROR;
    return status;
}

/* The asserts once an event instant has settled: reinit() and the new discrete values may move the
 * model out of its admissible region without an integration step.  The relations of asserts are no
 * event indicators (switching.py): each accepted step and each event is where they are checked. */
static fmi2Status check_asserts_after_event(Instance *c) {
    if (c->mode == MODE_INIT || c->mode == MODE_INSTANTIATED) return fmi2OK;
    return check_asserts(c);
}

/* ------------------------------------------------------------ discrete behaviour
 *
 * An event instant runs event iterations until no discrete variable changes.
 * One iteration: pre_d := d; evaluate FN_UPDATE with pre_d fixed until d
 * settles (a discrete value may read another one computed in the same
 * iteration, e.g. edge(up)); then apply the reinit() values to the states and
 * store the condition values as pre() of the when-conditions.  A when fires
 * when its condition is true and its pre() is false.  Sample clocks tick at
 * start + k * interval; initial() is true during initialisation only.
 */

static double tick_tol(double t);

/* At a time event the relations of time take the values they have just after it
 * (when time > 7 fires at 7). */
static double event_eval_time(double t) {
    for (int k = 0; k < N_TIME_EVENTS; k++)
        if (fabs(TIME_EVENTS[k] - t) <= tick_tol(t)) return fmax(t, nextafter(TIME_EVENTS[k], INFINITY));
    return t;
}

/* The blocks that FN_UPDATE solves at the event time t: at the current discrete values and, where the
 * discrete equations read pre() of algebraic variables, at their pre() values. */
static int update_blocks_solve(Instance *c, double t) {
    const long restarts = c->n_restarts;
    int r = blocks_solve_at(c, 0, t, &c->v[0], &c->v[OFF_INPUT]);
#if UPDATE_AT_PRE && N_DISCRETE > 0
    if (r == 0) {
        double u_pre[N_INPUTS];
        for (int k = 0; k < N_INPUTS; k++)
            u_pre[k] = k < N_INPUTS - N_DISCRETE ? c->v[OFF_INPUT + k] : c->pre_d[k - (N_INPUTS - N_DISCRETE)];
        r = blocks_solve_at(c, 0, t, &c->v[0], u_pre);
        /* A restart from the start values there is where the first point is solved from as well. */
        if (r == 0 && c->n_restarts != restarts) r = blocks_solve_at(c, 0, t, &c->v[0], &c->v[OFF_INPUT]);
    }
#else
    (void)restarts;
#endif
    if (r == EVAL_UNSOLVED) log_solve_failure(c);
    return r;
}

static int call_update(Instance *c, double *d_new, double *x_new, double *c_now) {
    double t = event_eval_time(c->time);
    if (update_blocks_solve(c, t)) return 1;
    const double *in[8] = {&t, &c->v[0], &c->v[OFF_INPUT], params_for(c, t, &c->v[0]),
                           c->pre_d, c->cond_pre, c->ticks, &c->init_flag};
    double *out[4] = {d_new, x_new, c_now, c->terminate_fired};
    return call_fn(c, FN_UPDATE, in, 8, out, 4);
}

static double tick_time(int s, long k) { return CLOCK_START[s] + (double)k * CLOCK_INTERVAL[s]; }
static double tick_tol(double t) { return 1e-10 * fmax(1.0, fabs(t)); }

/* -1: failure, 0: nothing changed (the instant is settled), 1: discrete values or states changed. */
static int discrete_iteration(Instance *c) {
    double d_new[ND1], x_new[NX1], c_now[NC1];
    double *d = &c->v[OFF_DISCRETE];
    if (update_parameters(c) != fmi2OK) return -1;
    for (int k = 0; k < N_DISCRETE; k++) c->pre_d[k] = d[k];
    int settled = 0;
    for (int pass = 0; pass <= N_DISCRETE + 1 && !settled; pass++) {
        if (call_update(c, d_new, x_new, c_now)) return -1;
        settled = 1;
        for (int k = 0; k < N_DISCRETE; k++) {
            if (d_new[k] != d[k]) settled = 0;
            d[k] = d_new[k];
        }
    }
    if (!settled) {
        log_message(c, fmi2Error, "logStatusError", "the discrete equations do not settle within one event iteration");
        return -1;
    }
    int changed = 0;
    for (int k = 0; k < N_DISCRETE; k++) {
        if (!isfinite(d[k])) {
            log_message(c, fmi2Error, "logStatusError", "a discrete variable is not finite after an event");
            return -1;
        }
        if (d[k] != c->pre_d[k]) changed = 1;
    }
    for (int i = 0; i < N_STATES; i++) {
        if (x_new[i] != c->v[i]) {
            if (!isfinite(x_new[i])) {
                log_message(c, fmi2Error, "logStatusError", "reinit() gives a state a value that is not finite");
                return -1;
            }
            c->v[i] = x_new[i];
            changed = 1;
            c->instant_states_changed = 1;
        }
    }
    for (int k = 0; k < N_CONDITIONS; k++) c->cond_pre[k] = c_now[k];
    for (int k = 0; k < N_TERMINATES; k++) {
        if (c->terminate_fired[k] != 0.0 && !c->terminated) {
            c->terminated = 1;
            log_message(c, fmi2OK, "logAll", TERMINATE_MESSAGES[k]);
        }
    }
    c->values_dirty = 1;
    return changed;
}

static void open_instant(Instance *c) {
    for (int s = 0; s < N_CLOCKS; s++) {
        /* Ticks that an importer stepped over without an event are gone. */
        while (tick_time(s, c->tick_index[s]) < c->time - tick_tol(c->time)) c->tick_index[s]++;
        c->ticks[s] = fabs(tick_time(s, c->tick_index[s]) - c->time) <= tick_tol(c->time) ? 1.0 : 0.0;
    }
    c->instant_open = 1;
    c->instant_states_changed = 0;
}

/* After the instant sample() and initial() are false again: their pre() values follow. */
static int close_instant(Instance *c) {
    double d_new[ND1], x_new[NX1], c_now[NC1];
    for (int s = 0; s < N_CLOCKS; s++) {
        if (c->ticks[s] != 0.0) c->tick_index[s]++;
        c->ticks[s] = 0.0;
    }
    c->init_flag = 0.0;
    c->instant_open = 0;
    if (N_CONDITIONS == 0) return 0;
    if (call_update(c, d_new, x_new, c_now)) return -1;
    for (int k = 0; k < N_CONDITIONS; k++) c->cond_pre[k] = c_now[k];
    return 0;
}

/* The first sample tick strictly after t, or INFINITY. */
static double next_tick(Instance *c, double t) {
    double next = INFINITY;
    for (int s = 0; s < N_CLOCKS; s++) {
        long k = c->tick_index[s];
        while (tick_time(s, k) <= t + tick_tol(t)) k++;
        next = fmin(next, tick_time(s, k));
    }
    return next;
}

static int is_tick(Instance *c, double t) {
    for (int s = 0; s < N_CLOCKS; s++)
        if (fabs(tick_time(s, c->tick_index[s]) - t) <= tick_tol(t)) return 1;
    return 0;
}

/* Indicator of a stored relation (sign s: +1 for >, >=; -1 for <, <=; R its stored value):
 * z - s * eps * (1 - 2 R) crosses zero a distance eps past the switching point. */
static int apply_hysteresis(Instance *c, double t, const double *x, double *z) {
    if (N_SCALES == 0) return 0;
    double scale[N_SCALES > 0 ? N_SCALES : 1];
    const double *in[4] = {&t, x, &c->v[OFF_INPUT], params_for(c, t, x)};
    double *out[1] = {scale};
    if (call_fn(c, FN_SCALES, in, 4, out, 1)) return 1;
    for (int m = 0; m < N_EVENT_INDICATORS && m < N_SCALES; m++) {
        int a = INDICATOR_CONDITION[m];
        if (a < 0) continue;
        double stored = c->cond_pre[a] != 0.0 ? 1.0 : 0.0;
        z[m] -= INDICATOR_SIGN[m] * RELATION_HYSTERESIS * scale[m] * (1.0 - 2.0 * stored);
    }
    return 0;
}

/* Initialisation: pre() of every discrete variable is its start value, conditions that
 * hold from the start do not fire, when initial() does. */
static int init_discrete(Instance *c) {
    double d_new[ND1], x_new[NX1], c_now[NC1];
    for (int k = 0; k < N_DISCRETE; k++) c->pre_d[k] = c->v[OFF_DISCRETE + k];
    for (int s = 0; s < N_CLOCKS; s++) {
        double k = ceil((c->time - CLOCK_START[s]) / CLOCK_INTERVAL[s] - 1e-9);
        c->tick_index[s] = k > 0.0 ? (long)k : 0;
        c->ticks[s] = 0.0;
    }
    c->init_flag = 0.0;
    if (call_update(c, d_new, x_new, c_now)) return -1;
    for (int k = 0; k < N_CONDITIONS; k++) c->cond_pre[k] = c_now[k];
    c->init_flag = 1.0;
    c->instant_open = 1;
    c->instant_states_changed = 0;
    if (discrete_iteration(c) < 0) return -1;
    return close_instant(c);
}

/* A whole event instant (Co-Simulation): iterate until the discrete variables settle. */
static int event_instant(Instance *c) {
    open_instant(c);
    for (int it = 0; !c->terminated; it++) {
        if (it >= MAX_EVENT_ITERATIONS) {
            log_message(c, fmi2Error, "logStatusError", "the event iteration does not converge");
            return -1;
        }
        int r = discrete_iteration(c);
        if (r < 0) return -1;
        if (r == 0) break;
    }
    return close_instant(c);
}

/* ---------------------------------------------------------------- common API */

FMI2_EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
FMI2_EXPORT const char *fmi2GetVersion(void) { return "2.0"; }

FMI2_EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    (void)n;
    (void)cats;
    ((Instance *)comp)->logging = on;
    return fmi2OK;
}

FMI2_EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String location,
                                          const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                                          fmi2Boolean logging) {
    (void)location;
    (void)visible;
    fmi2CallbackLogger logger = functions ? functions->logger : NULL;
    fmi2ComponentEnvironment env = functions ? functions->componentEnvironment : NULL;
    if (type != fmi2ModelExchange && type != fmi2CoSimulation) {
        if (logger) logger(env, name, fmi2Error, "logStatusError", "unknown FMU type");
        return NULL;
    }
    if (!guid || strcmp(guid, MODEL_GUID) != 0) {
        if (logger) logger(env, name, fmi2Error, "logStatusError", "GUID does not match the model description");
        return NULL;
    }
    Instance *c = (Instance *)calloc(1, sizeof(Instance));
    if (!c) return NULL;
    c->name = strdup(name ? name : MODEL_IDENTIFIER_STRING);
    c->logger = logger;
    c->env = env;
    c->logging = logging;
    c->mode = MODE_INSTANTIATED;
    c->type = type;
    c->rtol = DEFAULT_TOLERANCE;
    c->h_next = 0.0;
    c->arg = (const casadi_real **)calloc(MAX_ARG + 1, sizeof(casadi_real *));
    c->res = (casadi_real **)calloc(MAX_RES + 1, sizeof(casadi_real *));
    c->iw = (casadi_int *)calloc(MAX_IW + 1, sizeof(casadi_int));
    c->w = (casadi_real *)calloc(MAX_W + 1, sizeof(casadi_real));
    for (int k = 0; k < N_VALUES; k++) c->v[k] = DEFAULT_VALUES[k];
    c->v[VR_CS_INTEGRATOR] = CS_AUTO;
    c->ros_work = calloc(1, ros_work_size());
    c->params_dirty = 1;
    c->values_dirty = 1;
    return c;
}

FMI2_EXPORT void fmi2FreeInstance(fmi2Component comp) {
    Instance *c = (Instance *)comp;
    if (!c) return;
    free(c->arg);
    free(c->res);
    free(c->iw);
    free(c->w);
    free(c->ros_work);
    free(c->name);
    free(c);
}

FMI2_EXPORT fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean tolDefined, fmi2Real tol,
                                           fmi2Real start, fmi2Boolean stopDefined, fmi2Real stop) {
    Instance *c = (Instance *)comp;
    if (!isfinite(start) || (stopDefined && !(stop > start))) {
        /* An experiment that ends before it starts would integrate backwards or never end; one that ends
         * where it starts has nothing to simulate (a stop time left at its default by mistake). */
        char msg[256];
        snprintf(msg, sizeof msg, "fmi2SetupExperiment: start time %.17g and stop time %.17g: the stop time must "
                 "lie after the start time", start, stopDefined ? stop : NAN);
        log_message(c, fmi2Error, "logStatusError", msg);
        return fmi2Error;
    }
    c->rtol = tolDefined && tol > 0.0 ? tol : DEFAULT_TOLERANCE;
    c->time = start;
    c->h_next = 0.0;
    c->values_dirty = 1;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component comp) {
    Instance *c = (Instance *)comp;
    c->mode = MODE_INIT;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component comp) {
    Instance *c = (Instance *)comp;
    c->params_dirty = 1;
    if (update_values(c) != fmi2OK) return fmi2Error;
    if (init_discrete(c) != 0) {
        c->mode = MODE_ERROR;
        return fmi2Error;
    }
    c->mode = MODE_EVENT;
    /* Co-Simulation runs the event iteration at the start time itself (Model Exchange:
     * the importer calls fmi2NewDiscreteStates). */
    if (c->type == fmi2CoSimulation && event_instant(c) != 0) {
        c->mode = MODE_ERROR;
        return fmi2Error;
    }
    return check_asserts(c);
}

FMI2_EXPORT fmi2Status fmi2Terminate(fmi2Component comp) {
    Instance *c = (Instance *)comp;
    if (c->logging && c->type == fmi2CoSimulation) {
        char msg[256];
        snprintf(msg, sizeof msg,
                 "integrator statistics: steps=%ld rejected=%ld rhs=%ld jacobians=%ld lu=%ld switches=%ld factors=%ld "
                 "restarts=%ld final=%s",
                 c->n_steps, c->n_rejected, c->n_rhs, c->n_jac, c->n_lu, c->n_switches, c->n_factor, c->n_restarts,
                 c->cs_implicit ? "implicit" : "explicit");
        log_message(c, fmi2OK, "logStatistics", msg);
    }
    c->mode = MODE_TERMINATED;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2Reset(fmi2Component comp) {
    Instance *c = (Instance *)comp;
    for (int k = 0; k < N_VALUES; k++) c->v[k] = DEFAULT_VALUES[k];
    c->v[VR_CS_INTEGRATOR] = CS_AUTO;
    c->cs_implicit = c->stiff_count = c->calm_count = 0;
    memset(c->ros_work, 0, ros_work_size()); /* RODAS3's band form is decided anew */
    c->probe_accepted = c->probe_rejected = 0;
    c->n_steps = c->n_rejected = c->n_rhs = c->n_jac = c->n_lu = c->n_switches = c->n_factor = c->n_restarts = 0;
    for (int k = 0; k < N_STATES; k++) c->state_given[k] = 0;
    for (int k = 0; k < N_DISCRETE; k++) c->d_given[k] = 0;
    for (int a = 0; a < N_ASSERTS; a++) c->warned[a] = 0;
    for (int s = 0; s < N_CLOCKS; s++) {
        c->ticks[s] = 0.0;
        c->tick_index[s] = 0;
    }
    c->init_flag = 0.0;
    c->instant_open = 0;
    c->instant_states_changed = 0;
    c->terminated = 0;
    c->time = 0.0;
    c->h_next = 0.0;
    c->rtol = DEFAULT_TOLERANCE;
    c->mode = MODE_INSTANTIATED;
    c->params_dirty = 1;
    c->values_dirty = 1;
    return fmi2OK;
}

static fmi2Status check_vr(Instance *c, fmi2ValueReference vr) {
    if (vr > (fmi2ValueReference)VR_CS_INTEGRATOR) {
        log_message(c, fmi2Error, "logStatusError", "unknown value reference");
        return fmi2Error;
    }
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    Instance *c = (Instance *)comp;
    if (n == 0) return fmi2OK;
    if (update_values(c) != fmi2OK) return fmi2Error;
    for (size_t i = 0; i < n; i++) {
        if (check_vr(c, vr[i]) != fmi2OK) return fmi2Error;
        value[i] = c->v[vr[i]];
    }
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Integer value[]) {
    Instance *c = (Instance *)comp;
    if (n == 0) return fmi2OK;
    if (update_values(c) != fmi2OK) return fmi2Error;
    for (size_t i = 0; i < n; i++) {
        if (check_vr(c, vr[i]) != fmi2OK) return fmi2Error;
        value[i] = (fmi2Integer)llround(c->v[vr[i]]);
    }
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Boolean value[]) {
    Instance *c = (Instance *)comp;
    if (n == 0) return fmi2OK;
    if (update_values(c) != fmi2OK) return fmi2Error;
    for (size_t i = 0; i < n; i++) {
        if (check_vr(c, vr[i]) != fmi2OK) return fmi2Error;
        value[i] = c->v[vr[i]] != 0.0;
    }
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetString(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2String value[]) {
    (void)vr;
    (void)value;
    if (n == 0) return fmi2OK;
    log_message((Instance *)comp, fmi2Error, "logStatusError", "the model has no String variables");
    return fmi2Error;
}

static fmi2Status set_value(Instance *c, fmi2ValueReference vr, double value) {
    if (check_vr(c, vr) != fmi2OK) return fmi2Error;
    if (vr == VR_CS_INTEGRATOR) {
        if (value != CS_AUTO && value != CS_EXPLICIT && value != CS_IMPLICIT && value != CS_IMPLICIT_DENSE) {
            char msg[200];
            snprintf(msg, sizeof msg,
                     "_cs_integrator = %g: use 0 (automatic), 1 (explicit), 2 (implicit) or 3 (implicit, dense)", value);
            log_message(c, fmi2Error, "logStatusError", msg);
            return fmi2Error;
        }
        c->v[vr] = value;
        c->cs_implicit = value == CS_IMPLICIT || value == CS_IMPLICIT_DENSE;
        return fmi2OK;
    }
    c->v[vr] = value;
    if (vr < (fmi2ValueReference)N_STATES) c->state_given[vr] = 1;
    if (vr >= (fmi2ValueReference)OFF_DISCRETE && vr < (fmi2ValueReference)(OFF_DISCRETE + N_DISCRETE))
        c->d_given[vr - OFF_DISCRETE] = 1;
    if (vr >= (fmi2ValueReference)OFF_PARAM && vr < (fmi2ValueReference)OFF_OTHER) c->params_dirty = 1;
    c->values_dirty = 1;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
    for (size_t i = 0; i < n; i++)
        if (set_value((Instance *)comp, vr[i], value[i]) != fmi2OK) return fmi2Error;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Integer value[]) {
    for (size_t i = 0; i < n; i++)
        if (set_value((Instance *)comp, vr[i], (double)value[i]) != fmi2OK) return fmi2Error;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Boolean value[]) {
    for (size_t i = 0; i < n; i++)
        if (set_value((Instance *)comp, vr[i], value[i] ? 1.0 : 0.0) != fmi2OK) return fmi2Error;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetString(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2String value[]) {
    (void)vr;
    (void)value;
    if (n == 0) return fmi2OK;
    log_message((Instance *)comp, fmi2Error, "logStatusError", "the model has no String variables");
    return fmi2Error;
}

FMI2_EXPORT fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate *state) {
    (void)state;
    log_message((Instance *)comp, fmi2Error, "logStatusError", "FMU state handling is not supported");
    return fmi2Error;
}
FMI2_EXPORT fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate state) {
    (void)state;
    log_message((Instance *)comp, fmi2Error, "logStatusError", "FMU state handling is not supported");
    return fmi2Error;
}
FMI2_EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate *state) {
    (void)state;
    log_message((Instance *)comp, fmi2Error, "logStatusError", "FMU state handling is not supported");
    return fmi2Error;
}
FMI2_EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component comp, fmi2FMUstate state, size_t *size) {
    (void)state;
    (void)size;
    log_message((Instance *)comp, fmi2Error, "logStatusError", "FMU state handling is not supported");
    return fmi2Error;
}
FMI2_EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component comp, fmi2FMUstate state, fmi2Byte bytes[], size_t size) {
    (void)state;
    (void)bytes;
    (void)size;
    log_message((Instance *)comp, fmi2Error, "logStatusError", "FMU state handling is not supported");
    return fmi2Error;
}
FMI2_EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component comp, const fmi2Byte bytes[], size_t size, fmi2FMUstate *state) {
    (void)state;
    (void)bytes;
    (void)size;
    log_message((Instance *)comp, fmi2Error, "logStatusError", "FMU state handling is not supported");
    return fmi2Error;
}
FMI2_EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component comp, const fmi2ValueReference z[], size_t nz,
                                                    const fmi2ValueReference u[], size_t nu, const fmi2Real du[],
                                                    fmi2Real dz[]) {
    /* dz = (d z / d u) du for the unknowns z and the knowns u (FMI 2.0 argument order:
     * unknowns first).  Forward product of the CasADi-generated FN_DD: the knowns must be states or
     * inputs, the unknowns state derivatives or other computed variables (outputs). */
    Instance *c = (Instance *)comp;
    double seed_x[N_STATES > 0 ? N_STATES : 1] = {0}, seed_u[N_INPUTS > 0 ? N_INPUTS : 1] = {0};
    double d_der[N_STATES > 0 ? N_STATES : 1], d_other[N_OTHER > 0 ? N_OTHER : 1];
    for (size_t i = 0; i < nu; i++) {
        if (u[i] < (fmi2ValueReference)N_STATES) {
            seed_x[u[i]] += du[i];
        } else if (u[i] >= (fmi2ValueReference)OFF_INPUT && u[i] < (fmi2ValueReference)(OFF_INPUT + N_INPUTS - N_DISCRETE)) {
            seed_u[u[i] - OFF_INPUT] += du[i];
        } else {
            char msg[160];
            snprintf(msg, sizeof msg, "directional derivative: known value reference %u is not a state or an input", u[i]);
            log_message(c, fmi2Error, "logStatusError", msg);
            return fmi2Error;
        }
    }
    for (size_t i = 0; i < nz; i++) {
        if (z[i] < (fmi2ValueReference)OFF_DER || z[i] >= (fmi2ValueReference)N_VALUES ||
            (z[i] >= (fmi2ValueReference)OFF_INPUT && z[i] < (fmi2ValueReference)OFF_OTHER)) {
            char msg[160];
            snprintf(msg, sizeof msg,
                     "directional derivative: unknown value reference %u is not a state derivative or a computed variable", z[i]);
            log_message(c, fmi2Error, "logStatusError", msg);
            return fmi2Error;
        }
    }
    if (update_parameters(c) != fmi2OK) return fmi2Error;
    if (blocks_solve_here(c, 1)) return fmi2Error;
    const double *in[6] = {&c->time, &c->v[0], &c->v[OFF_INPUT], params_for_derivatives(c, c->time, &c->v[0]),
                           seed_x, seed_u};
    double *out[2] = {d_der, d_other};
    if (call_fn(c, FN_DD, in, 6, out, 2)) return fmi2Error;
    for (size_t i = 0; i < nz; i++)
        dz[i] = z[i] < (fmi2ValueReference)OFF_INPUT ? d_der[z[i] - OFF_DER] : d_other[z[i] - OFF_OTHER];
    return fmi2OK;
}

/* ---------------------------------------------------------- model exchange */

FMI2_EXPORT fmi2Status fmi2EnterEventMode(fmi2Component comp) {
    ((Instance *)comp)->mode = MODE_EVENT;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2NewDiscreteStates(fmi2Component comp, fmi2EventInfo *info) {
    Instance *c = (Instance *)comp;
    info->newDiscreteStatesNeeded = fmi2False;
    info->terminateSimulation = fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False;
    info->valuesOfContinuousStatesChanged = fmi2False;
    info->nextEventTimeDefined = fmi2False;
    info->nextEventTime = 0.0;
    if (!c->instant_open) open_instant(c);
    int r = discrete_iteration(c);
    if (r < 0 || (r == 0 && close_instant(c) != 0)) {
        c->mode = MODE_ERROR;
        return fmi2Error;
    }
    if (r == 0 && check_asserts_after_event(c) == fmi2Error) return fmi2Error;
    info->newDiscreteStatesNeeded = r > 0 && !c->terminated ? fmi2True : fmi2False;
    info->terminateSimulation = c->terminated ? fmi2True : fmi2False;
    info->valuesOfContinuousStatesChanged = c->instant_states_changed ? fmi2True : fmi2False;
    /* Time events: the integrator stops exactly where a relation of time switches. */
    for (int k = 0; k < N_TIME_EVENTS; k++) {
        if (TIME_EVENTS[k] > c->time * (1.0 + 1e-15) + 1e-300) {
            info->nextEventTimeDefined = fmi2True;
            info->nextEventTime = TIME_EVENTS[k];
            break;
        }
    }
    double tick = next_tick(c, c->time);
    if (tick < INFINITY && (!info->nextEventTimeDefined || tick < info->nextEventTime)) {
        info->nextEventTimeDefined = fmi2True;
        info->nextEventTime = tick;
    }
    c->values_dirty = 1;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2EnterContinuousTimeMode(fmi2Component comp) {
    ((Instance *)comp)->mode = MODE_CONTINUOUS;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2CompletedIntegratorStep(fmi2Component comp, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                                   fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation) {
    (void)noSetFMUStatePriorToCurrentPoint;
    Instance *c = (Instance *)comp;
    *enterEventMode = fmi2False;
    *terminateSimulation = fmi2False;
    /* Run-time asserts are checked on accepted steps only: trial points of the
     * integrator may legitimately leave the admissible region. */
    fmi2Status status = check_asserts(c);
    if (status == fmi2Error) *terminateSimulation = fmi2True;
    return status;
}

FMI2_EXPORT fmi2Status fmi2SetTime(fmi2Component comp, fmi2Real time) {
    Instance *c = (Instance *)comp;
    c->time = time;
    c->values_dirty = 1;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2SetContinuousStates(fmi2Component comp, const fmi2Real x[], size_t nx) {
    Instance *c = (Instance *)comp;
    if (nx != (size_t)N_STATES) return fmi2Error;
    for (size_t k = 0; k < nx; k++) c->v[k] = x[k];
    c->values_dirty = 1;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetDerivatives(fmi2Component comp, fmi2Real dx[], size_t nx) {
    Instance *c = (Instance *)comp;
    if (nx != (size_t)N_STATES) return fmi2Error;
    if (update_derivatives(c) != fmi2OK) return fmi2Error;
    for (size_t k = 0; k < nx; k++) {
        dx[k] = c->v[OFF_DER + k];
        if (!isfinite(dx[k])) {
            log_message(c, fmi2Error, "logStatusError", "state derivative is not finite");
            return fmi2Error;
        }
    }
    return fmi2OK;
}

/* Relations in continuous equations are evaluated literally; the indicators make
 * the integrator stop at each switching point and restart there.  In a model with
 * discrete behaviour, relations that are when-conditions or discrete values are
 * stored and change at events only; their indicators carry a hysteresis of
 * RELATION_HYSTERESIS so that the located crossing lies just past the switching
 * point, where the relation already has its new value. */
FMI2_EXPORT fmi2Status fmi2GetEventIndicators(fmi2Component comp, fmi2Real z[], size_t nz) {
    Instance *c = (Instance *)comp;
    if (nz != (size_t)N_EVENT_INDICATORS) return fmi2Error;
    if (nz == 0) return fmi2OK;
    if (update_parameters(c) != fmi2OK) return fmi2Error;
    const int r = events_at(c, c->time, &c->v[0], z);
    if (r == EVAL_UNSOLVED) log_solve_failure(c);
    if (r) return fmi2Error;
    /* FN_SCALES solves the blocks from the warm start that events_at has just checked (same point). */
    if (apply_hysteresis(c, c->time, &c->v[0], z)) return fmi2Error;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetContinuousStates(fmi2Component comp, fmi2Real x[], size_t nx) {
    Instance *c = (Instance *)comp;
    if (nx != (size_t)N_STATES) return fmi2Error;
    if (update_parameters(c) != fmi2OK) return fmi2Error;
    for (size_t k = 0; k < nx; k++) x[k] = c->v[k];
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component comp, fmi2Real x_nominal[], size_t nx) {
    (void)comp;
    for (size_t k = 0; k < nx; k++) x_nominal[k] = 1.0;
    return fmi2OK;
}

/* ------------------------------------------------------------ co-simulation
 *
 * fmi2DoStep integrates the Model Exchange equations from the current time to
 * t + h with the Dormand-Prince 5(4) pair (local extrapolation, FSAL) and step
 * size control on the embedded error estimate.  Inputs keep the values set
 * with fmi2SetReal over the whole step.  The integrator lands exactly on time
 * events; a sign change of an event indicator over a step rejects the step and
 * the crossing is bracketed by bisection (halving the step towards the known
 * crossing) until the bracket is below EVENT_TIME_TOL; the step then ends just
 * past the crossing and the derivatives are evaluated afresh there.  The model
 * asserts are checked after every accepted step, as in Model Exchange.
 */

#define NX (N_STATES > 0 ? N_STATES : 1)
#define NZ (N_EVENT_INDICATORS > 0 ? N_EVENT_INDICATORS : 1)
#define RK_STAGES 7
#define MAX_INTERNAL_STEPS 10000000L

static const double RK_C[RK_STAGES] = {0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0};
static const double RK_A[RK_STAGES][RK_STAGES - 1] = {
    {0.0},
    {1.0 / 5.0},
    {3.0 / 40.0, 9.0 / 40.0},
    {44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0},
    {19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0},
    {9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0},
    {35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0},
};
/* Difference of the 5th- and the embedded 4th-order weights. */
static const double RK_E[RK_STAGES] = {71.0 / 57600.0,     0.0,           -71.0 / 16695.0, 71.0 / 1920.0,
                                       -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0};

static double event_time_tol(double t) { return 1e-12 * fmax(1.0, fabs(t)); }

/* Right-hand side at (t, x) with the current inputs and parameters; 0 on success.  A block that does
 * not solve at a trial point rejects the step like a derivative that is not finite: the smaller
 * step retried then may stay where the block has a solution (a solution branch that ends inside the
 * step).  cs_unsolved keeps the failure for cs_fail's message until a step is accepted. */
static int cs_rhs(Instance *c, double t, const double *x, double *dx) {
    c->n_rhs++;
    const int r = eval_model(c, t, x, dx, c->scratch_other);
    if (r == EVAL_UNSOLVED) c->cs_unsolved = 1;
    if (r) return 1;
    for (int k = 0; k < N_STATES; k++)
        if (!isfinite(dx[k])) return 1;
    return 0;
}

static int cs_indicators(Instance *c, double t, const double *x, double *z) {
    if (N_EVENT_INDICATORS == 0) return 0;
    const int r = events_at(c, t, x, z);
    if (r == EVAL_UNSOLVED) c->cs_unsolved = 1; /* cs_fail reports the block */
    if (r) return 1;
    return apply_hysteresis(c, t, x, z);
}

/* Before the Rosenbrock method's Jacobian at (t, x): its blocks must solve there (blocks_solve_at);
 * a failure rejects the step as a failed right-hand side does. */
static int cs_jacobian_blocks_solve(Instance *c, double t, const double *x) {
    const int r = blocks_solve_at(c, 1, t, x, &c->v[OFF_INPUT]);
    if (r == EVAL_UNSOLVED) c->cs_unsolved = 1;
    return r;
}

static int is_time_event(double t) {
    for (int k = 0; k < N_TIME_EVENTS; k++)
        if (TIME_EVENTS[k] == t) return 1;
    return 0;
}

/* The first time event strictly after t, or INFINITY. */
static double next_time_event(double t) {
    double next = INFINITY;
    for (int k = 0; k < N_TIME_EVENTS; k++)
        if (TIME_EVENTS[k] > t && TIME_EVENTS[k] < next) next = TIME_EVENTS[k];
    return next;
}

/* Weight of state k in the error norm: relative tolerance, absolute part scaled by the nominal (1). */
static double error_scale(Instance *c, double x0, double x1) {
    const double nominal = 1.0;
    return c->rtol * (nominal + fmax(fabs(x0), fabs(x1)));
}

#include "rosenbrock.inc"

/* Automatic choice (VR_CS_INTEGRATOR = 0): start explicit; switch to RODAS3 after
 * STIFF_STEPS accepted steps on which Hairer's stiffness estimate h*|lambda| of
 * Dormand-Prince exceeds 3.25 (its stability boundary on the real axis is about
 * 3.3); switch back after STIFF_STEPS accepted implicit steps at which
 * h*min(|J|_1, |J|_inf), a bound of h times every eigenvalue, is below 2, i.e.
 * where the explicit method would be stable at the step the error allows.  Only
 * steps of the size the error control chose count.
 *
 * Hairer's estimate is |f(y1) - f(y6)| / |y1 - y6|, |J d| / |d| for one direction d: where
 * the Jacobian is far from normal it can lie far below the spectral radius.  In OpenLoopPlant with
 * dam.A = 1e-6 the level and the penstock flow form an oscillation of some 1e3 rad/s whose
 * Jacobian entries are 1e6 and 2 (1/A and g*A_p/L): the estimate stays between 0.5 and 1.9 while
 * Dormand-Prince runs at its stability limit (a third of its steps rejected).  So a second test
 * looks at what the stability limit does to the error control: after PROBE_WINDOW accepted
 * explicit steps of which at least PROBE_REJECTED as many were rejected by the error test, one
 * RODAS3 step of PROBE_FACTOR times the proposed step size is tried from the accepted point (and
 * discarded); if its error estimate accepts it, the problem is stiff there and the integrator
 * switches.  On a problem that is not stiff the order-3 method cannot meet the tolerance at
 * PROBE_FACTOR times the step of the order-5 one, and few steps are rejected in the first place:
 * no probe, or a failed one (costing one Jacobian, one LU and three right-hand sides). */
#define STIFF_STEPS 15
#define NONSTIFF_RESET 6
#define PROBE_WINDOW 50
#define PROBE_REJECTED 0.2
#define PROBE_FACTOR 4.0

static void cs_switch(Instance *c, int implicit, double t) {
    c->cs_implicit = implicit;
    c->stiff_count = c->calm_count = 0;
    c->probe_accepted = c->probe_rejected = 0;
    c->n_switches++;
    if (c->logging) {
        char msg[128];
        snprintf(msg, sizeof msg, "switched to the %s integrator at t = %.17g", implicit ? "implicit" : "explicit", t);
        log_message(c, fmi2OK, "logStatistics", msg);
    }
}

static fmi2Status cs_fail(Instance *c, const char *message) {
    if (c->cs_unsolved) {
        /* The steps were rejected because a block did not solve: that is the cause to report. */
        char prefix[256], msg[4096];
        const int shrunk = strncmp(message, "internal step size", 18) == 0;
        snprintf(prefix, sizeof prefix, shrunk ? "%s after retrying with smaller steps from t = %.17g: "
                                               : "%s at t = %.17g: ", message, c->time);
        format_solve_failure(c, prefix, msg, sizeof msg);
        log_message(c, fmi2Error, "logStatusError", msg);
        c->mode = MODE_ERROR;
        return fmi2Error;
    }
    log_message(c, fmi2Error, "logStatusError", message);
    c->mode = MODE_ERROR;
    return fmi2Error;
}

static fmi2Status cs_integrate(Instance *c, double t_end) {
    double x[NX], xs[NX], xs6[NX], x1[NX], k[RK_STAGES][NX], z0[NZ], z1[NZ];
    const int method = (int)c->v[VR_CS_INTEGRATOR];
    if (method != CS_AUTO) c->cs_implicit = method == CS_IMPLICIT || method == CS_IMPLICIT_DENSE;
    c->cs_unsolved = 0;
    double t = c->time;
    fmi2Status status = fmi2OK;
    if (update_parameters(c) != fmi2OK) return cs_fail(c, "evaluating the parameters failed");
    for (int i = 0; i < N_STATES; i++) x[i] = c->v[i];
    if (cs_indicators(c, t, x, z0)) return cs_fail(c, "evaluating the event indicators failed");
    int fresh = 1;              /* k[0] must be evaluated at (t, x) */
    double h = c->h_next;
    double bracket = INFINITY;  /* a crossing is known to happen by this time */
    long steps = 0;
    while (t < t_end) {
        if (++steps > MAX_INTERNAL_STEPS) return cs_fail(c, "too many internal integration steps");
        /* RODAS3 evaluates f(t, x) itself; it needs k[0] only for a first step size. */
        if (fresh && c->cs_implicit && h > 0.0) fresh = 0;
        if (fresh) {
            /* Just after a time event the relations of time take their new values. */
            double t_eval = is_time_event(t) ? nextafter(t, INFINITY) : t;
            if (cs_rhs(c, t_eval, x, k[0])) return cs_fail(c, "state derivative is not finite");
            fresh = 0;
            if (!(h > 0.0)) {
                double d0 = 0.0, d1 = 0.0;
                for (int i = 0; i < N_STATES; i++) {
                    double sc = error_scale(c, x[i], x[i]);
                    d0 = fmax(d0, fabs(x[i]) / sc);
                    d1 = fmax(d1, fabs(k[0][i]) / sc);
                }
                h = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 * fmax(1.0, fabs(t)) : 0.01 * d0 / d1;
            }
        }
        /* Where this step must end at the latest: communication point, time event, crossing bracket. */
        double t_stop = fmin(t_end, fmin(next_time_event(t), next_tick(c, t)));
        int forced = 0;
        double h_try = h;
        if (bracket < INFINITY) {
            if (bracket - t <= event_time_tol(t)) {
                h_try = bracket - t; /* step just past the located crossing */
                forced = 1;
            } else {
                h_try = fmin(h, 0.5 * (bracket - t));
            }
        }
        double t1 = t + h_try;
        if (!forced && t1 >= t_stop - event_time_tol(t_stop)) {
            h_try = t_stop - t;
            t1 = t_stop; /* land exactly */
            /* Landing here also reaches a crossing bracket (a crossing at a time event, located
             * to within the event-time resolution of t_stop), or the gap is below that resolution:
             * a rejected step would land here again with the same size and loop for ever, so this
             * is the step past the located crossing, taken whatever its error estimate. */
            if (t1 >= bracket || h_try <= event_time_tol(t_stop)) forced = 1;
        }
        int clipped = h_try < h;
        if (h_try < 1e-15 * fmax(1.0, fabs(t)) && !forced && t1 != t_stop)
            return cs_fail(c, "internal step size too small");

        const int implicit = c->cs_implicit;
        /* A step that ends on a time event sees the relations of time before it (left limit). */
        const double t1_eval = is_time_event(t1) ? nextafter(t1, -INFINITY) : t1;
        int failed = 0;
        double err = 0.0, rho = 0.0;
        if (implicit) {
            /* One RODAS3 step; just after a time event the relations of time take their new values. */
            failed = ros_step(c, is_time_event(t) ? nextafter(t, INFINITY) : t, t1_eval, x, h_try, x1, &err, &rho);
        } else {
            /* One Dormand-Prince step. */
            for (int s = 1; s < RK_STAGES && !failed; s++) {
                for (int i = 0; i < N_STATES; i++) {
                    double sum = 0.0;
                    for (int j = 0; j < s; j++) sum += RK_A[s][j] * k[j][i];
                    xs[i] = x[i] + h_try * sum;
                }
                if (s == RK_STAGES - 2)
                    for (int i = 0; i < N_STATES; i++) xs6[i] = xs[i];
                if (s == RK_STAGES - 1)
                    for (int i = 0; i < N_STATES; i++) x1[i] = xs[i];
                failed = cs_rhs(c, RK_C[s] == 1.0 ? t1_eval : t + RK_C[s] * h_try, xs, k[s]);
            }
            if (!failed)
                for (int i = 0; i < N_STATES; i++) {
                    double e = 0.0;
                    for (int s = 0; s < RK_STAGES; s++) e += RK_E[s] * k[s][i];
                    err = fmax(err, fabs(h_try * e) / error_scale(c, x[i], x1[i]));
                }
        }
        /* Step-size exponent: -1/(q+1) with q the order of the embedded solution. */
        const double expo = implicit ? -1.0 / 3.0 : -0.2;
        if (failed) {
            /* A trial point outside the model's domain: retry with a smaller step. */
            if (forced) return cs_fail(c, "state derivative is not finite");
            c->n_rejected++;
            h = 0.25 * h_try;
            continue;
        }
        if (!isfinite(err)) err = 1e10;
        if (err > 1.0 && !forced) {
            c->n_rejected++;
            if (!implicit) c->probe_rejected++;
            h = h_try * fmax(0.2, 0.9 * pow(err, expo));
            continue;
        }
        if (cs_indicators(c, t1, x1, z1)) return cs_fail(c, "evaluating the event indicators failed");
        int crossed = 0, touched = 0;
        for (int m = 0; m < N_EVENT_INDICATORS; m++) {
            if (z0[m] == 0.0) continue;
            if ((z0[m] > 0.0 && z1[m] < 0.0) || (z0[m] < 0.0 && z1[m] > 0.0)) crossed = 1;
            if (z1[m] == 0.0) touched = 1;
        }
        if (crossed && !forced) {
            c->n_rejected++;
            bracket = t1; /* reject: the crossing lies in (t, t1] */
            continue;
        }
        /* Accept. */
        c->n_steps++;
        c->cs_unsolved = 0;
        double fac = err > 0.0 ? fmin(5.0, fmax(0.2, 0.9 * pow(err, expo))) : 5.0;
        double h_new = h_try * fac;
        h = clipped ? fmax(h, h_new) : h_new;
        /* Steps cut short by a communication point, a time event or event location say
         * nothing about the step size the error allows: they do not count as evidence. */
        const int representative = !clipped && !forced && bracket == INFINITY;
        if (method == CS_AUTO && !representative) {
            /* no evidence either way */
        } else if (method == CS_AUTO && !implicit) {
            double num = 0.0, den = 0.0;
            for (int i = 0; i < N_STATES; i++) {
                double dk = k[RK_STAGES - 1][i] - k[RK_STAGES - 2][i], dx = x1[i] - xs6[i];
                num += dk * dk;
                den += dx * dx;
            }
            if (den > 0.0 && h_try * sqrt(num / den) > 3.25) {
                c->calm_count = 0;
                if (++c->stiff_count >= STIFF_STEPS) cs_switch(c, 1, t1);
            } else if (++c->calm_count >= NONSTIFF_RESET) {
                c->stiff_count = 0;
            }
            if (!c->cs_implicit && ++c->probe_accepted >= PROBE_WINDOW) {
                const double t_next = fmin(t_end, fmin(next_time_event(t1), next_tick(c, t1)));
                const double h_probe = PROBE_FACTOR * h;
                if (c->probe_rejected >= PROBE_REJECTED * c->probe_accepted && !touched && !is_time_event(t1) &&
                    !is_tick(c, t1) && t1 + h_probe < t_next - event_time_tol(t_next)) {
                    double err_probe = INFINITY, rho_probe = 0.0;
                    /* xs: the stage buffer, free after the step; the probe's step is not taken. */
                    if (ros_step(c, t1, t1 + h_probe, x1, h_probe, xs, &err_probe, &rho_probe) == 0 &&
                        err_probe <= 1.0) {
                        cs_switch(c, 1, t1);
                        h = h_probe;
                    }
                }
                c->probe_accepted = c->probe_rejected = 0;
            }
        } else if (method == CS_AUTO) {
            if (h * rho < 2.0) {
                if (++c->calm_count >= STIFF_STEPS) cs_switch(c, 0, t1);
            } else {
                c->calm_count = 0;
            }
        }
        t = t1;
        for (int i = 0; i < N_STATES; i++) {
            x[i] = x1[i];
            k[0][i] = k[RK_STAGES - 1][i]; /* first same as last */
        }
        if (implicit && !c->cs_implicit) fresh = 1; /* back to explicit: k[0] = f(t, x) is needed */
        for (int m = 0; m < N_EVENT_INDICATORS; m++) z0[m] = z1[m];
        c->time = t;
        for (int i = 0; i < N_STATES; i++) c->v[i] = x[i];
        c->values_dirty = 1;
        fmi2Status s_assert = check_asserts(c);
        if (s_assert == fmi2Error) return fmi2Error;
        if (s_assert > status) status = s_assert;
        if (forced || crossed || touched || is_time_event(t) || is_tick(c, t)) {
            /* Event: update the discrete variables (and reinit states), then restart
             * with the derivatives of the new relation values. */
            if (c->logging) {
                char msg[128];
                snprintf(msg, sizeof msg, "%s event at t = %.17g", is_time_event(t) || is_tick(c, t) ? "time" : "state", t);
                log_message(c, fmi2OK, "logAll", msg);
            }
            if (event_instant(c) != 0) return cs_fail(c, "the event iteration failed");
            fmi2Status s_event = check_asserts_after_event(c);
            if (s_event == fmi2Error) return fmi2Error;
            if (s_event > status) status = s_event;
            if (c->terminated) {
                /* terminate(): the step ends here (fmi2Discard, fmi2Terminated, fmi2LastSuccessfulTime = t). */
                c->time = t;
                c->values_dirty = 1;
                c->h_next = h;
                return fmi2Discard;
            }
            for (int i = 0; i < N_STATES; i++) x[i] = c->v[i];
            if (cs_indicators(c, t, x, z0)) return cs_fail(c, "evaluating the event indicators failed");
            bracket = INFINITY;
            fresh = 1;
        }
    }
    c->time = t_end;
    c->values_dirty = 1;
    c->h_next = h;
    return status;
}

FMI2_EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                                                   const fmi2Integer order[], const fmi2Real value[]) {
    (void)vr;
    (void)order;
    (void)value;
    if (nvr == 0) return fmi2OK;
    log_message((Instance *)comp, fmi2Error, "logStatusError", "the FMU cannot interpolate inputs");
    return fmi2Error;
}

FMI2_EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr,
                                                    const fmi2Integer order[], fmi2Real value[]) {
    (void)vr;
    (void)order;
    (void)value;
    if (nvr == 0) return fmi2OK;
    log_message((Instance *)comp, fmi2Error, "logStatusError", "output derivatives are not provided");
    return fmi2Error;
}

FMI2_EXPORT fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real currentCommunicationPoint,
                                  fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    (void)noSetFMUStatePriorToCurrentPoint;
    Instance *c = (Instance *)comp;
    if (c->type != fmi2CoSimulation) {
        log_message(c, fmi2Error, "logStatusError", "fmi2DoStep needs an instance of type fmi2CoSimulation");
        return fmi2Error;
    }
    if (c->mode == MODE_ERROR) {
        log_message(c, fmi2Error, "logStatusError", "the FMU is in an error state");
        return fmi2Error;
    }
    if (c->mode != MODE_EVENT && c->mode != MODE_CONTINUOUS) {
        log_message(c, fmi2Error, "logStatusError", "fmi2DoStep is allowed between fmi2ExitInitializationMode and fmi2Terminate only");
        return fmi2Error;
    }
    if (!(communicationStepSize >= 0.0)) {
        log_message(c, fmi2Error, "logStatusError", "the communication step size must not be negative");
        return fmi2Error;
    }
    if (fabs(currentCommunicationPoint - c->time) > 1e-9 * fmax(1.0, fabs(c->time))) {
        log_message(c, fmi2Error, "logStatusError", "currentCommunicationPoint is not the time of the FMU");
        return fmi2Error;
    }
    if (c->terminated) {
        log_message(c, fmi2Warning, "logStatusError", "the model has terminated the simulation (terminate())");
        return fmi2Discard;
    }
    c->time = currentCommunicationPoint;
    c->mode = MODE_CONTINUOUS;
    return cs_integrate(c, currentCommunicationPoint + communicationStepSize);
}

FMI2_EXPORT fmi2Status fmi2CancelStep(fmi2Component comp) {
    log_message((Instance *)comp, fmi2Error, "logStatusError", "fmi2DoStep always completes; there is no step to cancel");
    return fmi2Error;
}

FMI2_EXPORT fmi2Status fmi2GetStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Status *value) {
    (void)comp;
    (void)s;
    (void)value;
    return fmi2Discard;
}

FMI2_EXPORT fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Real *value) {
    Instance *c = (Instance *)comp;
    if (s != fmi2LastSuccessfulTime) return fmi2Discard;
    *value = c->time;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Integer *value) {
    (void)comp;
    (void)s;
    (void)value;
    return fmi2Discard;
}

FMI2_EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Boolean *value) {
    if (s != fmi2Terminated) return fmi2Discard;
    *value = ((Instance *)comp)->terminated ? fmi2True : fmi2False; /* set by terminate() */
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetStringStatus(fmi2Component comp, const fmi2StatusKind s, fmi2String *value) {
    (void)comp;
    (void)s;
    (void)value;
    return fmi2Discard;
}
