/* A small FMI 2.0 co-simulation FMU used by the runner's tests, compiled at test time.
 *
 * Variables: gain (parameter, vr 0), error_step (integer parameter, vr 1), nan_step (integer
 * parameter, vr 2), warn_step (integer parameter, vr 3), u (input, vr 10), echo = gain*u (output, vr 20, direct feedthrough),
 * integral = integral of gain*u over time (output, vr 21), steps (output, vr 22).
 * The integral is exact for an input that is linear over the step: with first-order hold it is
 * the trapezoidal sum, with zero-order hold the rectangle sum. error_step = k makes the k-th
 * fmi2DoStep (0-based) fail with fmi2Error; nan_step = k makes echo NaN from step k on;
 * warn_step = k makes the k-th fmi2DoStep return fmi2Warning (and still step).
 * -DPROBE_FAIL_STATUS=fmi2Fatal makes the injected failure fatal; fmi2Reset then refuses. A dead
 * (fatal) instance may only be freed: the first other call on one (fmi2Reset, fmi2Terminate,
 * fmi2DoStep, fmi2SetReal, fmi2GetReal) is remembered for the process, and every later
 * fmi2Instantiate refuses, naming it, so an importer that touches a dead instance fails visibly.
 * -DPROBE_OMIT_CANCEL_STEP / -DPROBE_OMIT_GET_STRING_STATUS leave functions out.
 * spring (output, vr 23) is a linear oscillator driven by gain*u (f_n = 1 Hz, zeta = 0.1, static
 * gain 1; RK4 over 8 substeps of the interpolated input), a plant an iteration converges on.
 * Misbehaviour for the isolated host's tests, at step PROBE_CRASH_STEP (default 3) of run
 * PROBE_CRASH_RUN (default 1; runs are counted by fmi2ExitInitializationMode in this process):
 * -DPROBE_SEGV writes through NULL, -DPROBE_ABORT calls abort(), -DPROBE_HANG loops forever,
 * -DPROBE_EXIT calls exit(7). -DPROBE_BROKEN_RESET makes fmi2Reset fail; -DPROBE_INSTANTIATE_ONCE
 * refuses a second fmi2Instantiate in the process. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef enum { fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime, fmi2Terminated } fmi2StatusKind;
typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
typedef struct {
    fmi2CallbackLogger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

#define EXPORT __attribute__((visibility("default")))
#ifndef PROBE_FAIL_STATUS
#define PROBE_FAIL_STATUS fmi2Error
#endif
#ifndef PROBE_GUID
#define PROBE_GUID "{probe-0001}"
#endif
#ifndef PROBE_CRASH_RUN
#define PROBE_CRASH_RUN 1
#endif
#ifndef PROBE_CRASH_STEP
#define PROBE_CRASH_STEP 3
#endif

static int runs; /* fmi2ExitInitializationMode calls in this process */
static const char *after_fatal; /* the first call on a fatal instance in this process, if any */

typedef struct {
    const fmi2CallbackFunctions *cb;
    char name[64];
    double gain, u, du, integral, time, y, v;
    int error_step, nan_step, warn_step, steps, fatal;
} Probe;

static void defaults(Probe *p) {
    p->gain = 1.0; p->error_step = -1; p->nan_step = -1; p->warn_step = -1;
    p->u = 0.0; p->du = 0.0; p->integral = 0.0; p->time = 0.0; p->steps = 0; p->fatal = 0;
    p->y = 0.0; p->v = 0.0;
}

/* Remembers the first call made on a dead instance. */
#define DEAD_CALL(p, fn) do { if ((p)->fatal && !after_fatal) after_fatal = fn; } while (0)

EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
EXPORT const char *fmi2GetVersion(void) { return "2.0"; }
EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) { return fmi2OK; }

EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String location,
                                     const fmi2CallbackFunctions *cb, fmi2Boolean visible, fmi2Boolean logging) {
    if (strcmp(guid, PROBE_GUID) != 0) {
        /* NULL category, printf arguments: exercises the importer's logger */
        cb->logger(cb->componentEnvironment, name, fmi2Error, NULL, "GUID %s does not match the binary's %s", guid, PROBE_GUID);
        return NULL;
    }
    if (type != fmi2CoSimulation || location == NULL || strncmp(location, "file://", 7) != 0) {
        cb->logger(cb->componentEnvironment, name, fmi2Error, "logStatusError", "bad type %d or resource location", (int)type);
        return NULL;
    }
    if (after_fatal) {
        cb->logger(cb->componentEnvironment, name, fmi2Error, "logStatusError",
                   "%s was called on an instance after it returned fmi2Fatal", after_fatal);
        return NULL;
    }
#ifdef PROBE_INSTANTIATE_ONCE
    static int instances;
    if (instances++ > 0) {
        cb->logger(cb->componentEnvironment, name, fmi2Error, "logStatusError", "this FMU can be instantiated once per process");
        return NULL;
    }
#endif
    Probe *p = cb->allocateMemory(1, sizeof(Probe));
    p->cb = cb;
    strncpy(p->name, name, sizeof p->name - 1);
    defaults(p);
    cb->logger(cb->componentEnvironment, name, fmi2OK, NULL, "instantiated %s", name);
    return p;
}
EXPORT void fmi2FreeInstance(fmi2Component c) { Probe *p = c; if (p) p->cb->freeMemory(p); }
EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tol_on, fmi2Real tol, fmi2Real start, fmi2Boolean stop_on, fmi2Real stop) {
    ((Probe *)c)->time = start; return fmi2OK;
}
EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) { return fmi2OK; }
EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) { runs++; return fmi2OK; }
EXPORT fmi2Status fmi2Terminate(fmi2Component c) { DEAD_CALL((Probe *)c, "fmi2Terminate"); return fmi2OK; }
EXPORT fmi2Status fmi2Reset(fmi2Component c) {
    Probe *p = c;
    DEAD_CALL(p, "fmi2Reset");
#ifdef PROBE_BROKEN_RESET
    p->cb->logger(p->cb->componentEnvironment, p->name, fmi2Error, "logStatusError", "fmi2Reset is not implemented");
    return fmi2Error;
#endif
    if (p->fatal) {
        p->cb->logger(p->cb->componentEnvironment, p->name, fmi2Error, "logStatusError", "fmi2Reset after fmi2Fatal is illegal");
        return fmi2Error;
    }
    defaults(p);
    return fmi2OK;
}

EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[]) {
    Probe *p = c;
    DEAD_CALL(p, "fmi2GetReal");
    for (size_t i = 0; i < n; i++) {
        switch (vr[i]) {
        case 0: v[i] = p->gain; break;
        case 10: v[i] = p->u; break;
        case 20: v[i] = (p->nan_step >= 0 && p->steps >= p->nan_step) ? NAN : p->gain * p->u; break;
        case 21: v[i] = p->integral; break;
        case 22: v[i] = p->steps; break;
        case 23: v[i] = p->y; break;
        default:
            p->cb->logger(p->cb->componentEnvironment, p->name, fmi2Error, "logStatusError", "no Real vr %u", vr[i]);
            return fmi2Error;
        }
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[]) {
    Probe *p = c;
    DEAD_CALL(p, "fmi2SetReal");
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == 0) p->gain = v[i];
        else if (vr[i] == 10) p->u = v[i];
        else return fmi2Error;
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    Probe *p = c;
    for (size_t i = 0; i < n; i++) v[i] = vr[i] == 1 ? p->error_step : vr[i] == 2 ? p->nan_step : p->warn_step;
    return fmi2OK;
}
EXPORT fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    Probe *p = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] == 1) p->error_step = v[i];
        else if (vr[i] == 2) p->nan_step = v[i];
        else if (vr[i] == 3) p->warn_step = v[i];
        else return fmi2Error;
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) { return fmi2Error; }
EXPORT fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) { return fmi2Error; }
EXPORT fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) { return fmi2Error; }
EXPORT fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) { return fmi2Error; }
EXPORT fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) { return fmi2Error; }
EXPORT fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { return fmi2Error; }
EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) { return fmi2Error; }
EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) { return fmi2Error; }
EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) { return fmi2Error; }
EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) { return fmi2Error; }
EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference a[], size_t na,
                                               const fmi2ValueReference b[], size_t nb, const fmi2Real dv[], fmi2Real df[]) { return fmi2Error; }
EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer order[], const fmi2Real v[]) {
    Probe *p = c;
    for (size_t i = 0; i < n; i++) {
        if (vr[i] != 10 || order[i] != 1) return fmi2Error;
        p->du = v[i];
    }
    return fmi2OK;
}
EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer o[], fmi2Real v[]) { return fmi2Error; }
EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean new_step) {
    Probe *p = c;
    DEAD_CALL(p, "fmi2DoStep");
    if (p->steps == p->error_step) {
        p->fatal = PROBE_FAIL_STATUS == fmi2Fatal;
#ifndef PROBE_SILENT_FAILURE
        p->cb->logger(p->cb->componentEnvironment, p->name, PROBE_FAIL_STATUS, NULL, "injected failure at step %d (t = %g)", p->steps, t);
#endif
        return PROBE_FAIL_STATUS;
    }
    if (fabs(t - p->time) > 1e-9) {
        p->cb->logger(p->cb->componentEnvironment, p->name, fmi2Error, "logStatusError", "doStep at t = %g, expected %g", t, p->time);
        return fmi2Error;
    }
    if (runs == PROBE_CRASH_RUN && p->steps == PROBE_CRASH_STEP) {
#if defined(PROBE_SEGV)
        *(volatile int *)0 = 1;
#elif defined(PROBE_ABORT)
        abort();
#elif defined(PROBE_HANG)
        for (volatile int spin = 1; spin;) {}
#elif defined(PROBE_EXIT)
        exit(7);
#endif
    }
    /* the oscillator y'' = w^2 (gain u(s) - y) - 2 zeta w y', RK4 over 8 substeps */
    const double w = 2.0 * 3.14159265358979323846, zeta = 0.1;
    const int sub = 8;
    double hs = h / sub;
    for (int k = 0; k < sub; k++) {
        double s0 = k * hs;
#define ACC(s, y, v) (w * w * (p->gain * (p->u + p->du * (s)) - (y)) - 2.0 * zeta * w * (v))
        double k1y = p->v, k1v = ACC(s0, p->y, p->v);
        double k2y = p->v + 0.5 * hs * k1v, k2v = ACC(s0 + 0.5 * hs, p->y + 0.5 * hs * k1y, p->v + 0.5 * hs * k1v);
        double k3y = p->v + 0.5 * hs * k2v, k3v = ACC(s0 + 0.5 * hs, p->y + 0.5 * hs * k2y, p->v + 0.5 * hs * k2v);
        double k4y = p->v + hs * k3v, k4v = ACC(s0 + hs, p->y + hs * k3y, p->v + hs * k3v);
#undef ACC
        p->y += hs / 6.0 * (k1y + 2.0 * k2y + 2.0 * k3y + k4y);
        p->v += hs / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    }
    p->integral += p->gain * h * (p->u + 0.5 * p->du * h);
    p->u += p->du * h; /* the interpolated input at the end of the step */
    p->time = t + h;
    p->steps++;
    if (p->steps - 1 == p->warn_step) {
        p->cb->logger(p->cb->componentEnvironment, p->name, fmi2Warning, "logStatusWarning", "step %d was suspicious", p->steps - 1);
        return fmi2Warning;
    }
    return fmi2OK;
}
#ifndef PROBE_OMIT_CANCEL_STEP
EXPORT fmi2Status fmi2CancelStep(fmi2Component c) { return fmi2Error; }
#endif
EXPORT fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v) { return fmi2Error; }
EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v) { return fmi2Error; }
EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v) { return fmi2Error; }
EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v) { return fmi2Error; }
#ifndef PROBE_OMIT_GET_STRING_STATUS
EXPORT fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v) { return fmi2Error; }
#endif
