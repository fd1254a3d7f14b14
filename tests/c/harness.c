/* A C importer of GearDyn's shared library, for valgrind and for reload and thread checks
 * (tests/python/test_c_harness.py runs it).
 *
 *   harness LIB.so GUID lifecycle        one full life cycle; prints the last outputs
 *   harness LIB.so GUID reload N         N x (dlopen, life cycle, dlclose); prints RSS growth
 *   harness LIB.so GUID threads N        N threads run the life cycle at once; each result must
 *                                        equal the serial one bit for bit
 *
 * The FMI 2.0 types are declared here as the standard's headers define them (all pointers and
 * ints), so the harness needs no headers of its own. */
#include <dlfcn.h>
#include <pthread.h>
#include <stdarg.h>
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
    void *lib;
    fmi2Component (*instantiate)(fmi2String, fmi2Type, fmi2String, fmi2String, const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
    void (*free_instance)(fmi2Component);
    fmi2Status (*setup)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real);
    fmi2Status (*enter_init)(fmi2Component);
    fmi2Status (*exit_init)(fmi2Component);
    fmi2Status (*terminate)(fmi2Component);
    fmi2Status (*reset)(fmi2Component);
    fmi2Status (*set_real)(fmi2Component, const fmi2ValueReference *, size_t, const fmi2Real *);
    fmi2Status (*get_real)(fmi2Component, const fmi2ValueReference *, size_t, fmi2Real *);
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
    api->lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!api->lib) {
        fprintf(stderr, "dlopen: %s\n", dlerror());
        return 0;
    }
#define SYM(field, name)                                        \
    *(void **)(&api->field) = dlsym(api->lib, name);            \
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

static long rss_kib(void) {
    FILE *f = fopen("/proc/self/status", "r");
    char line[256];
    long kib = -1;
    while (f && fgets(line, sizeof line, f))
        if (strncmp(line, "VmRSS:", 6) == 0) kib = atol(line + 6);
    if (f) fclose(f);
    return kib;
}

typedef struct {
    const Api *api;
    const char *guid;
    double out[3];
    int rc;
} Job;

static void *thread_main(void *p) {
    Job *j = p;
    char name[32];
    snprintf(name, sizeof name, "t%p", p);
    j->rc = life_cycle(j->api, j->guid, name, j->out);
    return NULL;
}

int main(int argc, char **argv) {
    if (argc < 4) {
        fprintf(stderr, "usage: harness LIB.so GUID lifecycle|reload N|threads N\n");
        return 2;
    }
    const char *lib = argv[1], *guid = argv[2], *mode = argv[3];
    int n = argc > 4 ? atoi(argv[4]) : 1;
    Api api;
    double out[3];
    if (strcmp(mode, "lifecycle") == 0) {
        if (!load(&api, lib) || life_cycle(&api, guid, "c", out)) return 1;
        printf("outputs %a %a %a\n", out[0], out[1], out[2]);
        dlclose(api.lib);
        return 0;
    }
    if (strcmp(mode, "reload") == 0) {
        long first = -1;
        for (int k = 0; k < n; k++) {
            if (!load(&api, lib) || life_cycle(&api, guid, "c", out)) return 1;
            dlclose(api.lib);
            /* After a fifth of the cycles: the first ones raise malloc's high-water mark (the
             * build cache's tables come and go with each load) by up to ~100 KiB before it
             * levels off; a leak keeps growing. */
            if (k == n / 5) first = rss_kib();
        }
        printf("reload %d cycles: resident set grew by %ld KiB over the last %d\n", n, rss_kib() - first, n - 1 - n / 5);
        return 0;
    }
    if (strcmp(mode, "threads") == 0) {
        if (!load(&api, lib) || life_cycle(&api, guid, "serial", out)) return 1;
        Job *jobs = calloc(n, sizeof *jobs);
        pthread_t *ids = calloc(n, sizeof *ids);
        for (int k = 0; k < n; k++) {
            jobs[k] = (Job){&api, guid, {0}, 0};
            pthread_create(&ids[k], NULL, thread_main, &jobs[k]);
        }
        int bad = 0;
        for (int k = 0; k < n; k++) {
            pthread_join(ids[k], NULL);
            bad |= jobs[k].rc != 0 || memcmp(jobs[k].out, out, sizeof out) != 0;
        }
        printf("threads %d: %s\n", n, bad ? "DIFFER from serial" : "bit-identical to serial");
        free(jobs);
        free(ids);
        dlclose(api.lib);
        return bad;
    }
    fprintf(stderr, "unknown mode %s\n", mode);
    return 2;
}
