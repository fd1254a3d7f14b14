/* A C importer of GearDyn's shared library, for valgrind, reload and thread checks, and for the
 * cross-check cases on every platform: built natively, by mingw-w64 for Wine and by the aarch64
 * cross gcc for qemu (tests/python/test_c_harness.py, tests/python/test_platforms.py).
 *
 *   harness LIB GUID lifecycle        one full life cycle; prints the last outputs
 *   harness LIB GUID reload N         N x (load, life cycle, unload); prints the memory growth
 *   harness LIB GUID threads N        N threads run the life cycle at once; each result must
 *                                     equal the serial one bit for bit
 *   harness LIB GUID case RESOURCES OPT IN VARS OUT
 *                                     a cross-check case as fmpy's simulate_fmu runs it: the FMU's
 *                                     defaults, StartTime/StopTime/StepSize/RelTol of OPT
 *                                     (<case>_ref.opt), the input series IN (<case>_in.csv, or -)
 *                                     interpolated as fmpy does, the outputs that VARS lists
 *                                     ("output NAME VR R|I", "input NAME VR") written to OUT as CSV
 *                                     with 17 significant digits, enough to name every double.
 *   harness LIB TOKEN lifecycle3 | reload3 N | threads3 N
 *                                     the same through the library's FMI 3.0 functions (TOKEN:
 *                                     the FMI 3.0 instantiationToken); lifecycle3 prints the
 *                                     outputs that lifecycle prints, bit for bit
 *
 * The FMI 2.0 and 3.0 types are declared here as the standard's headers define them (all pointers and
 * ints), so the harness needs no headers of its own. Build with -ffp-contract=off: the input
 * interpolation must round as numpy's does, never fused. */
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <math.h>

#ifdef _WIN32
#include <windows.h>
typedef HMODULE Lib;
static Lib lib_open(const char *path) { return LoadLibraryA(path); }
static void *lib_sym(Lib lib, const char *name) { return (void *)GetProcAddress(lib, name); }
static void lib_close(Lib lib) { FreeLibrary(lib); }
static const char *lib_error(void) {
    static char text[64];
    snprintf(text, sizeof text, "Windows error %lu", (unsigned long)GetLastError());
    return text;
}
/* The bytes allocated on the process heap, where Rust's allocator takes its memory: a leak shows
 * here whatever the working set does (Wine reports no private bytes). */
static long memory_kib(void) {
    HANDLE heap = GetProcessHeap();
    PROCESS_HEAP_ENTRY e;
    SIZE_T busy = 0;
    e.lpData = NULL;
    HeapLock(heap);
    while (HeapWalk(heap, &e))
        if (e.wFlags & PROCESS_HEAP_ENTRY_BUSY) busy += e.cbData;
    HeapUnlock(heap);
    return (long)(busy / 1024);
}
typedef HANDLE Thread;
typedef struct { void *(*fn)(void *); void *arg; } ThreadStart;
static DWORD WINAPI thread_trampoline(LPVOID p) {
    ThreadStart *s = p;
    s->fn(s->arg);
    free(s);
    return 0;
}
static void thread_start(Thread *t, void *(*fn)(void *), void *arg) {
    ThreadStart *s = malloc(sizeof *s);
    s->fn = fn;
    s->arg = arg;
    *t = CreateThread(NULL, 0, thread_trampoline, s, 0, NULL);
}
static void thread_join(Thread t) {
    WaitForSingleObject(t, INFINITE);
    CloseHandle(t);
}
#else
#include <dlfcn.h>
#include <pthread.h>
typedef void *Lib;
static Lib lib_open(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static void *lib_sym(Lib lib, const char *name) { return dlsym(lib, name); }
static void lib_close(Lib lib) { dlclose(lib); }
static const char *lib_error(void) { return dlerror(); }
/* The resident set. */
static long memory_kib(void) {
    FILE *f = fopen("/proc/self/status", "r");
    char line[256];
    long kib = -1;
    while (f && fgets(line, sizeof line, f))
        if (strncmp(line, "VmRSS:", 6) == 0) kib = atol(line + 6);
    if (f) fclose(f);
    return kib;
}
typedef pthread_t Thread;
static void thread_start(Thread *t, void *(*fn)(void *), void *arg) { pthread_create(t, NULL, fn, arg); }
static void thread_join(Thread t) { pthread_join(t, NULL); }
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
typedef int fmi2Status; /* 0 OK, 1 Warning, 2 Discard, 3 Error, 4 Fatal, 5 Pending */
typedef int fmi2Type;   /* 1 = fmi2CoSimulation */

typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
typedef void *(*fmi2CallbackAllocateMemory)(size_t, size_t);
typedef void (*fmi2CallbackFreeMemory)(void *);
typedef void (*fmi2StepFinished)(fmi2ComponentEnvironment, fmi2Status);
typedef struct {
    fmi2CallbackLogger logger;
    fmi2CallbackAllocateMemory allocateMemory;
    fmi2CallbackFreeMemory freeMemory;
    fmi2StepFinished stepFinished;
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

typedef struct {
    Lib lib;
    fmi2Component (*instantiate)(fmi2String, fmi2Type, fmi2String, fmi2String, const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
    void (*free_instance)(fmi2Component);
    fmi2Status (*setup)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real);
    fmi2Status (*enter_init)(fmi2Component);
    fmi2Status (*exit_init)(fmi2Component);
    fmi2Status (*terminate)(fmi2Component);
    fmi2Status (*reset)(fmi2Component);
    fmi2Status (*set_real)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Real *);
    fmi2Status (*get_real)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *);
    fmi2Status (*get_integer)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Integer *);
    fmi2Status (*do_step)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
    fmi2Status (*get_state)(fmi2Component, fmi2FMUstate *);
    fmi2Status (*set_state)(fmi2Component, fmi2FMUstate);
    fmi2Status (*free_state)(fmi2Component, fmi2FMUstate *);
    fmi2Status (*serialized_size)(fmi2Component, fmi2FMUstate, size_t *);
    fmi2Status (*serialize)(fmi2Component, fmi2FMUstate, fmi2Byte *, size_t);
    fmi2Status (*deserialize)(fmi2Component, const fmi2Byte *, size_t, fmi2FMUstate *);
} Api;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category, fmi2String message, ...) {
    (void)env;
    (void)name;
    (void)category;
    char text[2048];
    va_list args;
    va_start(args, message);
    vsnprintf(text, sizeof text, message, args);
    va_end(args);
    if (status >= 3) fprintf(stderr, "FMU error: %s\n", text);
}

static int load(Api *api, const char *path) {
    api->lib = lib_open(path);
    if (!api->lib) {
        fprintf(stderr, "cannot load %s: %s\n", path, lib_error());
        return 0;
    }
#define SYM(field, name)                                        \
    *(void **)(&api->field) = lib_sym(api->lib, name);          \
    if (!api->field) {                                          \
        fprintf(stderr, "missing symbol %s\n", name);           \
        return 0;                                               \
    }
    SYM(instantiate, "fmi2Instantiate");
    SYM(free_instance, "fmi2FreeInstance");
    SYM(setup, "fmi2SetupExperiment");
    SYM(enter_init, "fmi2EnterInitializationMode");
    SYM(exit_init, "fmi2ExitInitializationMode");
    SYM(terminate, "fmi2Terminate");
    SYM(reset, "fmi2Reset");
    SYM(set_real, "fmi2SetReal");
    SYM(get_real, "fmi2GetReal");
    SYM(get_integer, "fmi2GetInteger");
    SYM(do_step, "fmi2DoStep");
    SYM(get_state, "fmi2GetFMUstate");
    SYM(set_state, "fmi2SetFMUstate");
    SYM(free_state, "fmi2FreeFMUstate");
    SYM(serialized_size, "fmi2SerializedFMUstateSize");
    SYM(serialize, "fmi2SerializeFMUstate");
    SYM(deserialize, "fmi2DeSerializeFMUstate");
    return 1;
}

/* Value references of the table (modelDescription/modelDescription.xml). */
enum { VR_BRAKE_TORQUE = 2, VR_FAULT_DIAMETER = 80, VR_VIB_Y = 213, VR_MESH_FORCE = 216, VR_GEAR_ANGLE = 224 };

#define CHECK(call)                                                          \
    do {                                                                     \
        fmi2Status s_ = (call);                                              \
        if (s_ != 0) {                                                       \
            fprintf(stderr, "%s:%d: %s returned %d\n", __FILE__, __LINE__, #call, s_); \
            return 1;                                                        \
        }                                                                    \
    } while (0)

/* One life cycle: instantiate, initialise with a fault and a load, step, save, serialise,
 * restore, step again, reset, free. The outputs at the end go to out[3]. */
static int life_cycle(const Api *api, const char *guid, const char *name, double out[3]) {
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2Component c = api->instantiate(name, 1, guid, NULL, &cb, 0, 0);
    if (!c) {
        fprintf(stderr, "fmi2Instantiate failed\n");
        return 1;
    }
    const fmi2ValueReference params[2] = {VR_FAULT_DIAMETER, VR_BRAKE_TORQUE};
    const fmi2Real values[2] = {3e-3, 12.0};
    CHECK(api->setup(c, 0, 0.0, 0.0, 0, 0.0));
    CHECK(api->enter_init(c));
    CHECK(api->set_real(c, params, 2, values));
    CHECK(api->exit_init(c));
    double t = 0.0, h = 1e-3;
    for (int k = 0; k < 20; k++, t += h) CHECK(api->do_step(c, t, h, 1));
    fmi2FMUstate state = NULL, copy = NULL;
    CHECK(api->get_state(c, &state));
    size_t size = 0;
    CHECK(api->serialized_size(c, state, &size));
    fmi2Byte *bytes = malloc(size);
    CHECK(api->serialize(c, state, bytes, size));
    CHECK(api->deserialize(c, bytes, size, &copy));
    free(bytes);
    for (int k = 0; k < 10; k++, t += h) CHECK(api->do_step(c, t, h, 1));
    CHECK(api->set_state(c, copy));
    t -= 10 * h;
    for (int k = 0; k < 10; k++, t += h) CHECK(api->do_step(c, t, h, 1));
    const fmi2ValueReference outs[3] = {VR_VIB_Y, VR_MESH_FORCE, VR_GEAR_ANGLE};
    CHECK(api->get_real(c, outs, 3, out));
    CHECK(api->free_state(c, &state));
    /* `copy` is left for fmi2FreeInstance to free: the FMU owns its states. */
    CHECK(api->terminate(c));
    CHECK(api->reset(c));
    api->free_instance(c);
    return 0;
}

/* ---- FMI 3.0: the same library's fmi3* functions ---- */

typedef void *fmi3Instance;
typedef void *fmi3FMUState;
typedef int fmi3Status; /* 0 OK, 1 Warning, 2 Discard, 3 Error, 4 Fatal */
typedef void (*fmi3LogMessageCallback)(void *env, fmi3Status status, const char *category, const char *message);
typedef void (*fmi3IntermediateUpdateCallback)(void *, double, bool, bool, bool, bool, bool *, double *);

typedef struct {
    Lib lib;
    fmi3Instance (*instantiate)(const char *, const char *, const char *, bool, bool, bool, bool, const unsigned int *, size_t, void *,
                                fmi3LogMessageCallback, fmi3IntermediateUpdateCallback);
    void (*free_instance)(fmi3Instance);
    fmi3Status (*enter_init)(fmi3Instance, bool, double, double, bool, double);
    fmi3Status (*exit_init)(fmi3Instance);
    fmi3Status (*terminate)(fmi3Instance);
    fmi3Status (*reset)(fmi3Instance);
    fmi3Status (*set_float64)(fmi3Instance, const unsigned int *, size_t, const double *, size_t);
    fmi3Status (*get_float64)(fmi3Instance, const unsigned int *, size_t, double *, size_t);
    fmi3Status (*do_step)(fmi3Instance, double, double, bool, bool *, bool *, bool *, double *);
    fmi3Status (*get_state)(fmi3Instance, fmi3FMUState *);
    fmi3Status (*set_state)(fmi3Instance, fmi3FMUState);
    fmi3Status (*free_state)(fmi3Instance, fmi3FMUState *);
    fmi3Status (*serialized_size)(fmi3Instance, fmi3FMUState, size_t *);
    fmi3Status (*serialize)(fmi3Instance, fmi3FMUState, unsigned char *, size_t);
    fmi3Status (*deserialize)(fmi3Instance, const unsigned char *, size_t, fmi3FMUState *);
} Api3;

static void log3(void *env, fmi3Status status, const char *category, const char *message) {
    (void)env;
    (void)category;
    if (status >= 3) fprintf(stderr, "FMU error: %s\n", message);
}

static int load3(Api3 *api, const char *path) {
    api->lib = lib_open(path);
    if (!api->lib) {
        fprintf(stderr, "cannot load %s: %s\n", path, lib_error());
        return 0;
    }
    SYM(instantiate, "fmi3InstantiateCoSimulation");
    SYM(free_instance, "fmi3FreeInstance");
    SYM(enter_init, "fmi3EnterInitializationMode");
    SYM(exit_init, "fmi3ExitInitializationMode");
    SYM(terminate, "fmi3Terminate");
    SYM(reset, "fmi3Reset");
    SYM(set_float64, "fmi3SetFloat64");
    SYM(get_float64, "fmi3GetFloat64");
    SYM(do_step, "fmi3DoStep");
    SYM(get_state, "fmi3GetFMUState");
    SYM(set_state, "fmi3SetFMUState");
    SYM(free_state, "fmi3FreeFMUState");
    SYM(serialized_size, "fmi3SerializedFMUStateSize");
    SYM(serialize, "fmi3SerializeFMUState");
    SYM(deserialize, "fmi3DeserializeFMUState");
    return 1;
}

/* life_cycle through FMI 3.0: the same calls in the same order, so the same outputs. */
static int life_cycle3(const Api3 *api, const char *token, const char *name, double out[3]) {
    /* loggingOn: FMI 3.0 logs nothing, errors included, without it. */
    fmi3Instance c = api->instantiate(name, token, NULL, false, true, false, false, NULL, 0, NULL, log3, NULL);
    if (!c) {
        fprintf(stderr, "fmi3InstantiateCoSimulation failed\n");
        return 1;
    }
    const unsigned int params[2] = {VR_FAULT_DIAMETER, VR_BRAKE_TORQUE};
    const double values[2] = {3e-3, 12.0};
    CHECK(api->enter_init(c, false, 0.0, 0.0, false, 0.0));
    CHECK(api->set_float64(c, params, 2, values, 2));
    CHECK(api->exit_init(c));
    double t = 0.0, h = 1e-3, last = 0.0;
    bool event = false, stop = false, early = false;
    for (int k = 0; k < 20; k++, t += h) CHECK(api->do_step(c, t, h, true, &event, &stop, &early, &last));
    fmi3FMUState state = NULL, copy = NULL;
    CHECK(api->get_state(c, &state));
    size_t size = 0;
    CHECK(api->serialized_size(c, state, &size));
    unsigned char *bytes = malloc(size);
    CHECK(api->serialize(c, state, bytes, size));
    CHECK(api->deserialize(c, bytes, size, &copy));
    free(bytes);
    for (int k = 0; k < 10; k++, t += h) CHECK(api->do_step(c, t, h, true, &event, &stop, &early, &last));
    CHECK(api->set_state(c, copy));
    t -= 10 * h;
    for (int k = 0; k < 10; k++, t += h) CHECK(api->do_step(c, t, h, true, &event, &stop, &early, &last));
    if (event || stop || early || last != t) {
        fprintf(stderr, "fmi3DoStep: event %d, terminate %d, early return %d, last time %a (expected %a)\n", event, stop, early, last, t);
        return 1;
    }
    const unsigned int outs[3] = {VR_VIB_Y, VR_MESH_FORCE, VR_GEAR_ANGLE};
    CHECK(api->get_float64(c, outs, 3, out, 3));
    CHECK(api->free_state(c, &state));
    /* `copy` is left for fmi3FreeInstance to free: the FMU owns its states. */
    CHECK(api->terminate(c));
    CHECK(api->reset(c));
    api->free_instance(c);
    return 0;
}

typedef struct {
    const Api *api;
    const Api3 *api3;
    const char *guid;
    double out[3];
    int rc;
} Job;

static void *thread_main(void *p) {
    Job *j = p;
    char name[32];
    snprintf(name, sizeof name, "t%p", p);
    j->rc = j->api3 ? life_cycle3(j->api3, j->guid, name, j->out) : life_cycle(j->api, j->guid, name, j->out);
    return NULL;
}


/* ---- the cross-check case, as fmpy's simulate_fmu runs an FMI 2.0 Co-Simulation FMU ---- */

enum { MAX_VARS = 256, MAX_INPUTS = 16, MAX_ROWS = 4096, LINE = 8192 };

typedef struct {
    char name[128];
    fmi2ValueReference vr;
    int integer;
} Var;

/* math.isclose(a, b) with its default rel_tol = 1e-9, as fmpy compares times. */
static int isclose(double a, double b) {
    double m = fabs(a) > fabs(b) ? fabs(a) : fabs(b);
    return a == b || fabs(a - b) <= 1e-9 * m;
}

static double opt_value(const char *path, const char *key) {
    FILE *f = fopen(path, "r");
    char line[256];
    size_t n = strlen(key);
    while (f && fgets(line, sizeof line, f))
        if (strncmp(line, key, n) == 0 && line[n] == ',') {
            fclose(f);
            return strtod(line + n + 1, NULL);
        }
    if (f) fclose(f);
    fprintf(stderr, "%s: no %s\n", path, key);
    exit(2);
}

typedef struct {
    int rows, cols; /* cols: the inputs, without time */
    double t[MAX_ROWS];
    double v[MAX_INPUTS][MAX_ROWS];
    fmi2ValueReference vr[MAX_INPUTS];
} Series;

static int read_series(const char *path, const Var *inputs, int n_inputs, Series *s) {
    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "cannot open %s\n", path);
        return 0;
    }
    static char line[LINE];
    if (!fgets(line, sizeof line, f)) return 0;
    line[strcspn(line, "\r\n")] = 0;
    s->cols = 0;
    char *save = NULL, *tok = strtok_r(line, ",", &save); /* "time" */
    while ((tok = strtok_r(NULL, ",", &save))) {
        int found = 0;
        if (s->cols == MAX_INPUTS) {
            fprintf(stderr, "%s: more than %d inputs\n", path, MAX_INPUTS);
            return 0;
        }
        for (int k = 0; k < n_inputs; k++)
            if (strcmp(inputs[k].name, tok) == 0) {
                s->vr[s->cols++] = inputs[k].vr;
                found = 1;
            }
        if (!found) {
            fprintf(stderr, "%s: %s is not an input\n", path, tok);
            return 0;
        }
    }
    s->rows = 0;
    while (fgets(line, sizeof line, f)) {
        if (s->rows == MAX_ROWS) {
            fprintf(stderr, "%s: more than %d rows\n", path, MAX_ROWS);
            return 0;
        }
        if (!strchr(line, '\n') && !feof(f)) {
            fprintf(stderr, "%s: a line longer than %d characters\n", path, LINE);
            return 0;
        }
        char *p = line, *end;
        s->t[s->rows] = strtod(p, &end);
        for (int c = 0; c <= s->cols; c++) {
            if (end == p) {
                fprintf(stderr, "%s row %d: not a number in column %d\n", path, s->rows + 2, c + 1);
                return 0;
            }
            p = end;
            if (c == s->cols) break;
            if (*p != ',') {
                fprintf(stderr, "%s row %d: %d columns expected\n", path, s->rows + 2, s->cols + 1);
                return 0;
            }
            p++;
            s->v[c][s->rows] = strtod(p, &end);
        }
        if (*p != '\n' && *p != '\r' && *p != 0) {
            fprintf(stderr, "%s row %d: more than %d columns\n", path, s->rows + 2, s->cols + 1);
            return 0;
        }
        s->rows++;
    }
    fclose(f);
    return 1;
}

/* fmpy's Input.interpolate of a continuous input at `time`. */
static double interpolate(const Series *s, int c, double time, int after_event) {
    int n = s->rows, i0 = 0;
    if (n < 2) return s->v[c][0];
    while (i0 < n && s->t[i0] < time) i0++; /* numpy.searchsorted, side left */
    if (i0 == 0) return s->v[c][0];
    if (i0 == n) return s->v[c][n - 1];
    if (isclose(time, s->t[i0]) && i0 < n - 1 && isclose(s->t[i0], s->t[i0 + 1])) {
        if (after_event)
            while (i0 < n - 1 && isclose(s->t[i0], s->t[i0 + 1])) i0++;
        return s->v[c][i0];
    }
    i0 -= 1;
    double t0 = s->t[i0], t1 = s->t[i0 + 1];
    double w0 = (t1 - time) / (t1 - t0);
    double w1 = 1 - w0;
    return w0 * s->v[c][i0] + w1 * s->v[c][i0 + 1];
}

/* Input.nextEvent: the first time where two rows share a time, after `time`. */
static double next_event(const Series *s, double time) {
    for (int i = 0; i + 1 < s->rows; i++)
        if (s->t[i] == s->t[i + 1] && s->t[i] > time && !isclose(s->t[i], time)) return s->t[i];
    return INFINITY;
}

static int apply_inputs(const Api *api, fmi2Component c, const Series *s, double time, int after_event) {
    if (!s) return 0;
    double v[MAX_INPUTS];
    for (int k = 0; k < s->cols; k++) v[k] = interpolate(s, k, time, after_event);
    return api->set_real(c, s->vr, (size_t)s->cols, v);
}

static int record(FILE *out, const Api *api, fmi2Component c, double time, const Var *outs, int n) {
    fprintf(out, "%.17g", time);
    for (int k = 0; k < n; k++) {
        if (outs[k].integer) {
            fmi2Integer x;
            if (api->get_integer(c, &outs[k].vr, 1, &x)) return 1;
            fprintf(out, ",%d", x);
        } else {
            fmi2Real x;
            if (api->get_real(c, &outs[k].vr, 1, &x)) return 1;
            fprintf(out, ",%.17g", x);
        }
    }
    fputc('\n', out);
    return 0;
}

static int run_case(const Api *api, const char *guid, char **argv) {
    const char *resources = argv[0], *opt = argv[1], *in = argv[2], *vars_file = argv[3], *out_file = argv[4];
    static Var outs[MAX_VARS], ins[MAX_VARS];
    int n_out = 0, n_in = 0;
    FILE *vf = fopen(vars_file, "r");
    char kind[16], type[4];
    Var v;
    while (vf && fscanf(vf, "%15s %127s %u", kind, v.name, &v.vr) == 3) {
        if (strcmp(kind, "output") == 0 ? n_out == MAX_VARS : n_in == MAX_INPUTS) {
            fprintf(stderr, "%s: more than %d outputs or %d inputs\n", vars_file, MAX_VARS, MAX_INPUTS);
            return 2;
        }
        v.integer = 0;
        if (strcmp(kind, "output") == 0) {
            if (fscanf(vf, "%3s", type) != 1) return 2;
            v.integer = type[0] == 'I';
            outs[n_out++] = v;
        } else {
            ins[n_in++] = v;
        }
    }
    if (vf) fclose(vf);
    static Series series;
    Series *s = NULL;
    if (strcmp(in, "-") != 0) {
        if (!read_series(in, ins, n_in, &series)) return 2;
        s = &series;
    }
    double start = opt_value(opt, "StartTime"), stop = opt_value(opt, "StopTime");
    double interval = opt_value(opt, "StepSize"), tol = opt_value(opt, "RelTol");
    fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    fmi2Component c = api->instantiate("instance", 1, guid, resources, &cb, 0, 0);
    if (!c) {
        fprintf(stderr, "fmi2Instantiate failed\n");
        return 1;
    }
    /* Binary mode: the same bytes on every platform (no CR before each LF on Windows). */
    FILE *out = fopen(out_file, "wb");
    if (!out) return 2;
    fprintf(out, "time");
    for (int k = 0; k < n_out; k++) fprintf(out, ",%s", outs[k].name);
    fputc('\n', out);
    double time = start;
    CHECK(api->setup(c, 1, tol, time, 1, stop));
    CHECK(api->enter_init(c));
    CHECK(apply_inputs(api, c, s, time, 0));
    CHECK(api->exit_init(c));
    CHECK(record(out, api, c, time, outs, n_out));
    for (long n_steps = 0;;) {
        if (time > stop || isclose(time, stop)) break;
        double regular = start + (double)(n_steps + 1) * interval, next = regular;
        double event = s ? next_event(s, time) : INFINITY;
        /* The FMU can handle variable communication steps: an input event between two output
         * points is a communication point of its own. */
        if (next > event && !isclose(next, event)) next = event;
        if (next > stop && !isclose(next, stop)) next = stop;
        CHECK(apply_inputs(api, c, s, time, 1));
        CHECK(api->do_step(c, time, next - time, 1));
        time = next;
        CHECK(record(out, api, c, time, outs, n_out));
        /* As fmpy counts: an event's step leaves the next regular point where it was. */
        if (isclose(time, regular)) n_steps++;
    }
    fclose(out);
    CHECK(api->terminate(c));
    api->free_instance(c);
    return 0;
}

int main(int argc, char **argv) {
    if (argc < 4) {
        fprintf(stderr, "usage: harness LIB GUID lifecycle|reload N|threads N|case RESOURCES OPT IN VARS OUT\n"
                        "       harness LIB TOKEN lifecycle3|reload3 N|threads3 N\n");
        return 2;
    }
    const char *lib = argv[1], *guid = argv[2], *mode = argv[3];
    int n = argc > 4 ? atoi(argv[4]) : 1;
    Api api;
    Api3 api3;
    double out[3];
    if (strcmp(mode, "case") == 0) {
        if (argc < 9) {
            fprintf(stderr, "case needs RESOURCES OPT IN VARS OUT\n");
            return 2;
        }
        if (!load(&api, lib)) return 1;
        int rc = run_case(&api, guid, argv + 4);
        lib_close(api.lib);
        return rc;
    }
    if (strcmp(mode, "lifecycle") == 0) {
        if (!load(&api, lib) || life_cycle(&api, guid, "c", out)) return 1;
        printf("outputs %a %a %a\n", out[0], out[1], out[2]);
        lib_close(api.lib);
        return 0;
    }
    if (strcmp(mode, "reload") == 0) {
        long first = -1;
        for (int k = 0; k < n; k++) {
            if (!load(&api, lib) || life_cycle(&api, guid, "c", out)) return 1;
            lib_close(api.lib);
            /* After a fifth of the cycles: the first ones raise malloc's high-water mark (the
             * build cache's tables come and go with each load) by up to ~100 KiB before it
             * levels off; a leak keeps growing. */
            if (k == n / 5) first = memory_kib();
        }
        printf("reload %d cycles: memory grew by %ld KiB over the last %d\n", n, memory_kib() - first, n - 1 - n / 5);
        return 0;
    }
    if (strcmp(mode, "lifecycle3") == 0) {
        if (!load3(&api3, lib) || life_cycle3(&api3, guid, "c", out)) return 1;
        printf("outputs %a %a %a\n", out[0], out[1], out[2]);
        lib_close(api3.lib);
        return 0;
    }
    if (strcmp(mode, "reload3") == 0) {
        long first = -1;
        for (int k = 0; k < n; k++) {
            if (!load3(&api3, lib) || life_cycle3(&api3, guid, "c", out)) return 1;
            lib_close(api3.lib);
            if (k == n / 5) first = memory_kib(); /* as in reload */
        }
        printf("reload3 %d cycles: memory grew by %ld KiB over the last %d\n", n, memory_kib() - first, n - 1 - n / 5);
        return 0;
    }
    int fmi3 = strcmp(mode, "threads3") == 0;
    if (strcmp(mode, "threads") == 0 || fmi3) {
        if (fmi3 ? !load3(&api3, lib) || life_cycle3(&api3, guid, "serial", out) : !load(&api, lib) || life_cycle(&api, guid, "serial", out)) return 1;
        Job *jobs = calloc(n, sizeof *jobs);
        Thread *ids = calloc(n, sizeof *ids);
        for (int k = 0; k < n; k++) {
            jobs[k] = (Job){&api, fmi3 ? &api3 : NULL, guid, {0}, 0};
            thread_start(&ids[k], thread_main, &jobs[k]);
        }
        int bad = 0;
        for (int k = 0; k < n; k++) {
            thread_join(ids[k]);
            bad |= jobs[k].rc != 0 || memcmp(jobs[k].out, out, sizeof out) != 0;
        }
        printf("threads %d: %s\n", n, bad ? "DIFFER from serial" : "bit-identical to serial");
        free(jobs);
        free(ids);
        lib_close(fmi3 ? api3.lib : api.lib);
        return bad;
    }
    fprintf(stderr, "unknown mode %s\n", mode);
    return 2;
}
