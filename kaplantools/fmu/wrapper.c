/* FMI 2.0 Model Exchange and Co-Simulation wrapper around CasADi-generated
 * model functions.  Co-Simulation integrates the Model Exchange equations with
 * an embedded Runge-Kutta method (Dormand-Prince 5(4)) with error control,
 * time events and state-event location (see fmi2DoStep).
 *
 * model_data.h (generated per model) defines the sizes, the value-reference
 * layout, default values, message tables and includes the CasADi header.
 * All values live in one double array indexed by value reference.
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

typedef struct {
    char *name;
    fmi2CallbackLogger logger;
    fmi2ComponentEnvironment env;
    int logging;
    Mode mode;
    double time;
    double v[N_VALUES > 0 ? N_VALUES : 1];
    int state_given[N_STATES > 0 ? N_STATES : 1];
    int params_dirty;
    int values_dirty;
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
} Instance;

static void log_message(Instance *c, fmi2Status status, const char *category, const char *text) {
    char buf[2048];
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
    return fn(c->arg, c->res, c->iw, c->w, 0);
}

static fmi2Status update_parameters(Instance *c) {
    if (!c->params_dirty) return fmi2OK;
    double p_ind[N_INDEPENDENT > 0 ? N_INDEPENDENT : 1];
    for (int k = 0; k < N_INDEPENDENT; k++) p_ind[k] = c->v[OFF_PARAM + INDEPENDENT[k]];
    const double *in[1] = {p_ind};
    double *out[1] = {&c->v[OFF_PARAM]};
    if (call_fn(c, FN_PARAM, in, 1, out, 1)) return fmi2Error;
    if (c->mode == MODE_INSTANTIATED || c->mode == MODE_INIT) {
        double x0[N_STATES > 0 ? N_STATES : 1];
        const double *in2[3] = {&c->time, &c->v[OFF_INPUT], &c->v[OFF_PARAM]};
        double *out2[1] = {x0};
        if (call_fn(c, FN_START, in2, 3, out2, 1)) return fmi2Error;
        for (int k = 0; k < N_STATES; k++)
            if (!c->state_given[k]) c->v[k] = x0[k];
    }
    c->params_dirty = 0;
    c->values_dirty = 1;
    return fmi2OK;
}

static fmi2Status update_values(Instance *c) {
    if (update_parameters(c) != fmi2OK) return fmi2Error;
    if (!c->values_dirty) return fmi2OK;
    const double *in[4] = {&c->time, &c->v[0], &c->v[OFF_INPUT], &c->v[OFF_PARAM]};
    double *out[2] = {&c->v[OFF_DER], &c->v[OFF_OTHER]};
    if (call_fn(c, FN_EVAL, in, 4, out, 2)) return fmi2Error;
    c->values_dirty = 0;
    return fmi2OK;
}

/* The derivatives alone, for the integrator's right-hand-side calls: the other variables are not
 * written (the generated code skips what only they need) and stay to be computed on the next read. */
static fmi2Status update_derivatives(Instance *c) {
    if (update_parameters(c) != fmi2OK) return fmi2Error;
    if (!c->values_dirty) return fmi2OK;
    const double *in[4] = {&c->time, &c->v[0], &c->v[OFF_INPUT], &c->v[OFF_PARAM]};
    double *out[2] = {&c->v[OFF_DER], NULL};
    if (call_fn(c, FN_EVAL, in, 4, out, 2)) return fmi2Error;
    return fmi2OK;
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
    const double *in[4] = {&c->time, &c->v[0], &c->v[OFF_INPUT], &c->v[OFF_PARAM]};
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
    free(c->name);
    free(c);
}

FMI2_EXPORT fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean tolDefined, fmi2Real tol,
                                           fmi2Real start, fmi2Boolean stopDefined, fmi2Real stop) {
    (void)stopDefined;
    (void)stop;
    Instance *c = (Instance *)comp;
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
    c->mode = MODE_EVENT;
    return check_asserts(c);
}

FMI2_EXPORT fmi2Status fmi2Terminate(fmi2Component comp) {
    ((Instance *)comp)->mode = MODE_TERMINATED;
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2Reset(fmi2Component comp) {
    Instance *c = (Instance *)comp;
    for (int k = 0; k < N_VALUES; k++) c->v[k] = DEFAULT_VALUES[k];
    for (int k = 0; k < N_STATES; k++) c->state_given[k] = 0;
    for (int a = 0; a < N_ASSERTS; a++) c->warned[a] = 0;
    c->time = 0.0;
    c->h_next = 0.0;
    c->rtol = DEFAULT_TOLERANCE;
    c->mode = MODE_INSTANTIATED;
    c->params_dirty = 1;
    c->values_dirty = 1;
    return fmi2OK;
}

static fmi2Status check_vr(Instance *c, fmi2ValueReference vr) {
    if (vr >= (fmi2ValueReference)N_VALUES) {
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
    c->v[vr] = value;
    if (vr < (fmi2ValueReference)N_STATES) c->state_given[vr] = 1;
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
FMI2_EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component comp, const fmi2ValueReference u[], size_t nu,
                                                    const fmi2ValueReference z[], size_t nz, const fmi2Real du[],
                                                    fmi2Real dz[]) {
    (void)u;
    (void)nu;
    (void)z;
    (void)nz;
    (void)du;
    (void)dz;
    log_message((Instance *)comp, fmi2Error, "logStatusError", "directional derivatives are not provided");
    return fmi2Error;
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
    /* Time events: the integrator stops exactly where a relation of time switches. */
    for (int k = 0; k < N_TIME_EVENTS; k++) {
        if (TIME_EVENTS[k] > c->time * (1.0 + 1e-15) + 1e-300) {
            info->nextEventTimeDefined = fmi2True;
            info->nextEventTime = TIME_EVENTS[k];
            break;
        }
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

/* Relations are evaluated literally (no hysteresis); the indicators only make
 * the integrator stop at each switching point and restart there. */
FMI2_EXPORT fmi2Status fmi2GetEventIndicators(fmi2Component comp, fmi2Real z[], size_t nz) {
    Instance *c = (Instance *)comp;
    if (nz != (size_t)N_EVENT_INDICATORS) return fmi2Error;
    if (nz == 0) return fmi2OK;
    if (update_parameters(c) != fmi2OK) return fmi2Error;
    const double *in[4] = {&c->time, &c->v[0], &c->v[OFF_INPUT], &c->v[OFF_PARAM]};
    double *out[1] = {z};
    if (call_fn(c, FN_EVENTS, in, 4, out, 1)) return fmi2Error;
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

/* Right-hand side at (t, x) with the current inputs and parameters; 0 on success. */
static int cs_rhs(Instance *c, double t, const double *x, double *dx) {
    const double *in[4] = {&t, x, &c->v[OFF_INPUT], &c->v[OFF_PARAM]};
    double *out[2] = {dx, c->scratch_other};
    if (call_fn(c, FN_EVAL, in, 4, out, 2)) return 1;
    for (int k = 0; k < N_STATES; k++)
        if (!isfinite(dx[k])) return 1;
    return 0;
}

static int cs_indicators(Instance *c, double t, const double *x, double *z) {
    if (N_EVENT_INDICATORS == 0) return 0;
    const double *in[4] = {&t, x, &c->v[OFF_INPUT], &c->v[OFF_PARAM]};
    double *out[1] = {z};
    return call_fn(c, FN_EVENTS, in, 4, out, 1);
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

static fmi2Status cs_fail(Instance *c, const char *message) {
    log_message(c, fmi2Error, "logStatusError", message);
    c->mode = MODE_ERROR;
    return fmi2Error;
}

static fmi2Status cs_integrate(Instance *c, double t_end) {
    double x[NX], xs[NX], x1[NX], k[RK_STAGES][NX], z0[NZ], z1[NZ];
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
        double t_stop = fmin(t_end, next_time_event(t));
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
        }
        int clipped = h_try < h;
        if (h_try < 1e-15 * fmax(1.0, fabs(t)) && !forced && t1 != t_stop)
            return cs_fail(c, "internal step size too small");

        /* One Dormand-Prince step. */
        int failed = 0;
        for (int s = 1; s < RK_STAGES && !failed; s++) {
            for (int i = 0; i < N_STATES; i++) {
                double sum = 0.0;
                for (int j = 0; j < s; j++) sum += RK_A[s][j] * k[j][i];
                xs[i] = x[i] + h_try * sum;
            }
            if (s == RK_STAGES - 1)
                for (int i = 0; i < N_STATES; i++) x1[i] = xs[i];
            failed = cs_rhs(c, s == RK_STAGES - 1 ? t1 : t + RK_C[s] * h_try, xs, k[s]);
        }
        if (failed) {
            /* A trial point outside the model's domain: retry with a smaller step. */
            if (forced) return cs_fail(c, "state derivative is not finite");
            h = 0.25 * h_try;
            continue;
        }
        double err = 0.0;
        for (int i = 0; i < N_STATES; i++) {
            double e = 0.0;
            for (int s = 0; s < RK_STAGES; s++) e += RK_E[s] * k[s][i];
            err = fmax(err, fabs(h_try * e) / error_scale(c, x[i], x1[i]));
        }
        if (!isfinite(err)) err = 1e10;
        if (err > 1.0 && !forced) {
            h = h_try * fmax(0.2, 0.9 * pow(err, -0.2));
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
            bracket = t1; /* reject: the crossing lies in (t, t1] */
            continue;
        }
        /* Accept. */
        double fac = err > 0.0 ? fmin(5.0, fmax(0.2, 0.9 * pow(err, -0.2))) : 5.0;
        double h_new = h_try * fac;
        h = clipped ? fmax(h, h_new) : h_new;
        t = t1;
        for (int i = 0; i < N_STATES; i++) {
            x[i] = x1[i];
            k[0][i] = k[RK_STAGES - 1][i]; /* first same as last */
        }
        for (int m = 0; m < N_EVENT_INDICATORS; m++) z0[m] = z1[m];
        c->time = t;
        for (int i = 0; i < N_STATES; i++) c->v[i] = x[i];
        c->values_dirty = 1;
        fmi2Status s_assert = check_asserts(c);
        if (s_assert == fmi2Error) return fmi2Error;
        if (s_assert > status) status = s_assert;
        if (forced || crossed || touched || is_time_event(t)) {
            /* Event: restart with the derivatives of the new relation values. */
            if (c->logging) {
                char msg[128];
                snprintf(msg, sizeof msg, "%s event at t = %.17g", is_time_event(t) ? "time" : "state", t);
                log_message(c, fmi2OK, "logAll", msg);
            }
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
    (void)comp;
    if (s != fmi2Terminated) return fmi2Discard;
    *value = fmi2False; /* the FMU never asks to end the simulation */
    return fmi2OK;
}

FMI2_EXPORT fmi2Status fmi2GetStringStatus(fmi2Component comp, const fmi2StatusKind s, fmi2String *value) {
    (void)comp;
    (void)s;
    (void)value;
    return fmi2Discard;
}
