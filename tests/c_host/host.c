/*
 * A small FMI 2.0 co-simulation importer for the tests: loads the FMU's shared library with
 * dlopen, resolves every common and co-simulation function, and drives the API like an
 * importer, including the state functions and the error paths. Run by tests/python under
 * valgrind (no leaks, no invalid reads or writes).
 *
 * usage: host LIB.so GUID RESOURCE_URI VR_OMEGA_Z VR_ROOT_FORCE_X VR_TIP_DISP_Z VR_AERO1_FORCE_Z
 * (value references read from the FMU's modelDescription.xml by the caller)
 */
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *fmi2Component;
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
typedef void *fmi2ComponentEnvironment;
typedef struct {
    void (*logger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(fmi2ComponentEnvironment, fmi2Status);
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

static int n_errors_logged = 0;
static int failures = 0;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category, fmi2String message, ...) {
    char buf[4096];
    va_list ap;
    va_start(ap, message);
    vsnprintf(buf, sizeof buf, message, ap);
    va_end(ap);
    (void)env;
    if (status >= fmi2Error) n_errors_logged++;
    fprintf(stderr, "[%s %s %d] %s\n", name, category, (int)status, buf);
}

#define CHECK(cond, what) do { if (!(cond)) { fprintf(stderr, "FAIL: %s (line %d)\n", what, __LINE__); failures++; } } while (0)

static const char *NAMES[] = {
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate", "fmi2FreeInstance",
    "fmi2SetupExperiment", "fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset",
    "fmi2GetReal", "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal", "fmi2SetInteger",
    "fmi2SetBoolean", "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate", "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives", "fmi2DoStep", "fmi2CancelStep", "fmi2GetStatus",
    "fmi2GetRealStatus", "fmi2GetIntegerStatus", "fmi2GetBooleanStatus", "fmi2GetStringStatus",
};

int main(int argc, char **argv) {
    if (argc != 8) {
        fprintf(stderr, "usage: %s LIB GUID URI VR_OMEGA_Z VR_ROOT_FORCE_X VR_TIP_DISP_Z VR_AERO1_FORCE_Z\n", argv[0]);
        return 2;
    }
    void *lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "dlopen: %s\n", dlerror()); return 1; }
    for (size_t i = 0; i < sizeof NAMES / sizeof NAMES[0]; i++) CHECK(dlsym(lib, NAMES[i]) != NULL, NAMES[i]);

    fmi2Component (*instantiate)(fmi2String, fmi2Type, fmi2String, fmi2String, const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean) = dlsym(lib, "fmi2Instantiate");
    void (*freeInstance)(fmi2Component) = dlsym(lib, "fmi2FreeInstance");
    fmi2Status (*setup)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) = dlsym(lib, "fmi2SetupExperiment");
    fmi2Status (*enterInit)(fmi2Component) = dlsym(lib, "fmi2EnterInitializationMode");
    fmi2Status (*exitInit)(fmi2Component) = dlsym(lib, "fmi2ExitInitializationMode");
    fmi2Status (*terminate)(fmi2Component) = dlsym(lib, "fmi2Terminate");
    fmi2Status (*reset)(fmi2Component) = dlsym(lib, "fmi2Reset");
    fmi2Status (*getReal)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *) = dlsym(lib, "fmi2GetReal");
    fmi2Status (*setReal)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Real *) = dlsym(lib, "fmi2SetReal");
    fmi2Status (*getString)(fmi2Component, const fmi2ValueReference *, size_t, fmi2String *) = dlsym(lib, "fmi2GetString");
    fmi2Status (*doStep)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) = dlsym(lib, "fmi2DoStep");
    fmi2Status (*getState)(fmi2Component, fmi2FMUstate *) = dlsym(lib, "fmi2GetFMUstate");
    fmi2Status (*setState)(fmi2Component, fmi2FMUstate) = dlsym(lib, "fmi2SetFMUstate");
    fmi2Status (*freeState)(fmi2Component, fmi2FMUstate *) = dlsym(lib, "fmi2FreeFMUstate");
    fmi2Status (*stateSize)(fmi2Component, fmi2FMUstate, size_t *) = dlsym(lib, "fmi2SerializedFMUstateSize");
    fmi2Status (*serialize)(fmi2Component, fmi2FMUstate, fmi2Byte *, size_t) = dlsym(lib, "fmi2SerializeFMUstate");
    fmi2Status (*deserialize)(fmi2Component, const fmi2Byte *, size_t, fmi2FMUstate *) = dlsym(lib, "fmi2DeSerializeFMUstate");
    fmi2Status (*getRealStatus)(fmi2Component, fmi2StatusKind, fmi2Real *) = dlsym(lib, "fmi2GetRealStatus");
    fmi2Status (*cancel)(fmi2Component) = dlsym(lib, "fmi2CancelStep");
    fmi2String (*version)(void) = dlsym(lib, "fmi2GetVersion");
    if (failures) return 1;
    CHECK(strcmp(version(), "2.0") == 0, "fmi2GetVersion");

    const char *guid = argv[2], *uri = strlen(argv[3]) ? argv[3] : NULL;
    fmi2ValueReference vr_w = (fmi2ValueReference)atoi(argv[4]), vr_f = (fmi2ValueReference)atoi(argv[5]);
    fmi2ValueReference vr_tip = (fmi2ValueReference)atoi(argv[6]), vr_a = (fmi2ValueReference)atoi(argv[7]);
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};

    /* error paths */
    CHECK(instantiate("bad", fmi2CoSimulation, "{not-the-guid}", uri, &cb, 0, 0) == NULL, "wrong GUID refused");
    CHECK(instantiate("me", fmi2ModelExchange, guid, uri, &cb, 0, 0) == NULL, "model exchange refused");
    CHECK(instantiate(NULL, fmi2CoSimulation, guid, uri, &cb, 0, 0) == NULL, "NULL name refused");
    CHECK(doStep(NULL, 0, 1e-3, 0) == fmi2Error, "NULL component");
    fmi2Component c = instantiate("host", fmi2CoSimulation, guid, uri, &cb, 0, 0);
    CHECK(c != NULL, "instantiate");
    if (!c) return 1;
    CHECK(doStep(c, 0.0, 1e-3, 0) == fmi2Error, "doStep before initialisation");
    CHECK(exitInit(c) == fmi2Error, "exit before enter");
    CHECK(setup(c, 0, 0, 0.0, 0, 0) == fmi2OK, "setup");
    CHECK(enterInit(c) == fmi2OK, "enter");
    fmi2Real w = 44.4;
    CHECK(setReal(c, &vr_w, 1, &w) == fmi2OK, "set omega");
    CHECK(exitInit(c) == fmi2OK, "exit");
    fmi2ValueReference unknown = 987654;
    fmi2Real v;
    CHECK(getReal(c, &unknown, 1, &v) == fmi2Error, "unknown value reference");
    CHECK(reset(c) == fmi2OK, "reset after error");
    CHECK(setup(c, 0, 0, 0.0, 0, 0) == fmi2OK && enterInit(c) == fmi2OK, "setup again");
    fmi2Real nan = NAN;
    CHECK(setReal(c, &vr_w, 1, &nan) == fmi2Error, "NaN refused");
    CHECK(reset(c) == fmi2OK, "reset");
    CHECK(getReal(c, NULL, 1, &v) == fmi2Error, "NULL value references");
    fmi2String s = NULL;
    CHECK(getString(c, NULL, 0, &s) == fmi2Error, "getString before initialisation");
    /* fmi2CancelStep is allowed only while an asynchronous step is pending (never, here):
       an illegal call sequence, which leaves the state as it was */
    CHECK(cancel(c) == fmi2Error, "cancel (no step pending)");
    CHECK(setup(c, 0, 0, 0.0, 0, 0) == fmi2OK && enterInit(c) == fmi2OK, "an illegal call sequence leaves the state");
    CHECK(setReal(c, &unknown, 1, &w) == fmi2Error, "unknown value reference in initialisation");
    /* an error terminates the instance (as the Reference FMUs do): reset to go on */
    CHECK(exitInit(c) == fmi2Error, "terminated after an error");
    CHECK(reset(c) == fmi2OK, "reset after the error");

    /* a run with state save/restore */
    CHECK(setup(c, 0, 0, 0.0, 0, 0) == fmi2OK && enterInit(c) == fmi2OK, "setup 3");
    CHECK(setReal(c, &vr_w, 1, &w) == fmi2OK, "omega");
    CHECK(exitInit(c) == fmi2OK, "exit 3");
    double t = 0, h = 1e-3;
    fmi2FMUstate st = NULL;
    double tip_at_save = 0, out1[200], out2[200];
    for (int k = 0; k < 400; k++) {
        fmi2Real load = 500.0 * sin(0.05 * k);
        CHECK(setReal(c, &vr_a, 1, &load) == fmi2OK, "aero load");
        if (k == 200) {
            CHECK(getState(c, &st) == fmi2OK, "getFMUstate");
            getReal(c, &vr_tip, 1, &tip_at_save);
        }
        CHECK(doStep(c, t, h, 0) == fmi2OK, "doStep");
        t += h;
        if (k >= 200) CHECK(getReal(c, &vr_tip, 1, &out1[k - 200]) == fmi2OK, "get tip");
    }
    fmi2Real f_root;
    CHECK(getReal(c, &vr_f, 1, &f_root) == fmi2OK && f_root > 1e4, "radial root force");
    size_t n = 0;
    CHECK(stateSize(c, st, &n) == fmi2OK && n > 0, "state size");
    fmi2Byte *bytes = malloc(n);
    CHECK(serialize(c, st, bytes, n) == fmi2OK, "serialize");
    CHECK(serialize(c, st, bytes, n - 1) == fmi2Error, "serialize into a short buffer");
    fmi2FMUstate st2 = NULL;
    CHECK(deserialize(c, bytes, n, &st2) == fmi2OK, "deserialize");
    CHECK(setState(c, st2) == fmi2OK, "setFMUstate");
    t = 0.2;
    double tip;
    getReal(c, &vr_tip, 1, &tip);
    CHECK(tip == tip_at_save, "restored output");
    for (int k = 200; k < 400; k++) {
        fmi2Real load = 500.0 * sin(0.05 * k);
        setReal(c, &vr_a, 1, &load);
        CHECK(doStep(c, t, h, 0) == fmi2OK, "doStep after restore");
        t += h;
        getReal(c, &vr_tip, 1, &out2[k - 200]);
    }
    CHECK(memcmp(out1, out2, sizeof out1) == 0, "bitwise identical after restore");
    fmi2Real last = -1;
    CHECK(getRealStatus(c, fmi2LastSuccessfulTime, &last) == fmi2OK && fabs(last - 0.4) < 1e-12, "last successful time");
    CHECK(terminate(c) == fmi2OK, "terminate");
    bytes[n / 2] ^= 0x40;
    fmi2FMUstate bad = NULL;
    CHECK(deserialize(c, bytes, n, &bad) == fmi2Error && bad == NULL, "corrupt state bytes refused");
    CHECK(deserialize(c, bytes, 10, &bad) == fmi2Error, "truncated state bytes refused");
    free(bytes);
    CHECK(freeState(c, &st) == fmi2OK && st == NULL, "free state");
    CHECK(freeState(c, &st2) == fmi2OK, "free state 2");
    freeInstance(c);
    dlclose(lib);
    CHECK(n_errors_logged >= 8, "errors were logged");
    if (failures) { fprintf(stderr, "%d failures\n", failures); return 1; }
    printf("OK\n");
    return 0;
}
