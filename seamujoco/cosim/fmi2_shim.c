/* seamujoco's FMI 2 binary: a loader in front of pythonfmu's runtime.
 *
 * pythonfmu's binary (binaries/linux64/pythonfmu-export.so beside this one) leaves the
 * Python C API undefined, to be found in the host process; a host that is not Python
 * (a C or C++ master, an FMU checker) cannot dlopen it with RTLD_NOW. This library needs
 * nothing but libdl: on the first FMI call it makes the Python runtime's symbols global
 * (the host's own, where it has them; else libpython, named by $SEAMUJOCO_LIBPYTHON or by
 * the soname of the Python that built the FMU, found on the host's library path), then
 * loads pythonfmu's binary and forwards every FMI 2 function to it. No path of the
 * building machine is compiled in. Built by seamujoco.cosim.build with the system's C
 * compiler, PYTHON_SONAME and MODEL_GUID defined on its command line.
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef PYTHON_SONAME
#error "PYTHON_SONAME must name the libpython to load, e.g. libpython3.11.so.1.0"
#endif

typedef void* fmi2Component;
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char* fmi2String;
typedef char fmi2Byte;
typedef void* fmi2FMUstate;
typedef int fmi2Status; /* fmi2OK 0 ... fmi2Fatal 4 */

static void* runtime = NULL;
static char failure[8192] = "";

static void load(void)
{
    if (runtime != NULL || failure[0] != '\0') {
        return;
    }
    /* the Python runtime's symbols, global: the host's where it is Python */
    if (dlsym(RTLD_DEFAULT, "Py_IsInitialized") == NULL) {
        const char* name = getenv("SEAMUJOCO_LIBPYTHON");
        if (name == NULL || name[0] == '\0') {
            name = PYTHON_SONAME;
        }
        void* python = dlopen(name, RTLD_NOW | RTLD_GLOBAL);
        if (python == NULL) {
            snprintf(failure, sizeof failure,
                     "seamujoco FMU: cannot load the Python runtime %s (%s); put its folder "
                     "on LD_LIBRARY_PATH or name the file in SEAMUJOCO_LIBPYTHON",
                     name, dlerror());
            return;
        }
        /* started here and never finalised: pythonfmu finalises an interpreter it started
           itself when the process exits, and modules such as scipy's crash in that (the
           lift's FMU in a C host); one it finds running it leaves alone */
        int (*is_initialized)(void) = (int (*)(void))dlsym(python, "Py_IsInitialized");
        void (*initialize)(int) = (void (*)(int))dlsym(python, "Py_InitializeEx");
        void* (*save_thread)(void) = (void* (*)(void))dlsym(python, "PyEval_SaveThread");
        if (is_initialized && initialize && save_thread && !is_initialized()) {
            initialize(0);
            save_thread(); /* the GIL released: pythonfmu takes it per call */
        }
    }
    Dl_info self;
    if (dladdr((void*)&load, &self) == 0 || self.dli_fname == NULL) {
        snprintf(failure, sizeof failure, "seamujoco FMU: cannot find its own binary");
        return;
    }
    char path[4096];
    snprintf(path, sizeof path, "%s", self.dli_fname);
    char* slash = strrchr(path, '/');
    size_t folder = slash ? (size_t)(slash - path + 1) : 0;
    snprintf(path + folder, sizeof path - folder, "pythonfmu-export.so");
    runtime = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (runtime == NULL) {
        snprintf(failure, sizeof failure, "seamujoco FMU: cannot load %s (%s)", path,
                 dlerror());
    }
}

/* unloaded with this library, as the host unloads the FMU: pythonfmu's binary would
   otherwise stay loaded and run its static destructors at the process's exit, after the
   host's Python has been finalised (seen as glibc's "corrupted double-linked list") */
__attribute__((destructor)) static void unload(void)
{
    if (runtime != NULL) {
        dlclose(runtime);
        runtime = NULL;
    }
}

static void* symbol(const char* name)
{
    load();
    if (runtime == NULL) {
        fprintf(stderr, "%s\n", failure);
        return NULL;
    }
    return dlsym(runtime, name);
}

/* a forwarding function per FMI 2 entry point: its type, name, parameters, arguments, and
   what it returns when the runtime is missing */
#define FORWARD(type, name, params, args, missing)                 \
    type name params                                               \
    {                                                              \
        static type(*target) params = NULL;                        \
        if (target == NULL) {                                      \
            *(void**)(&target) = symbol(#name);                    \
            if (target == NULL) {                                  \
                return missing;                                    \
            }                                                      \
        }                                                          \
        return target args;                                        \
    }

FORWARD(const char*, fmi2GetTypesPlatform, (void), (), "default")
FORWARD(const char*, fmi2GetVersion, (void), (), "2.0")
FORWARD(fmi2Status, fmi2SetDebugLogging,
        (fmi2Component c, fmi2Boolean on, size_t n, const fmi2String categories[]),
        (c, on, n, categories), 4)
#ifndef MODEL_GUID
#error "MODEL_GUID must be the guid of the FMU's modelDescription.xml"
#endif

typedef void (*fmi2Logger)(void*, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
typedef struct {
    fmi2Logger logger;
    void* (*allocate)(size_t, size_t);
    void (*release)(void*);
    void (*step_finished)(void*, fmi2Status);
    void* environment;
} fmi2CallbackFunctions;

/* Real ports read and written here, without Python: a seamujoco slave whose reals are one
   buffer indexed by value reference (seamujoco.cosim.slaves._PortSlave) hands this library
   the buffer once its model has started, with flags it keeps: [0] gets here, [1] sets
   here, [2] set here since the slave last looked, [3] whether such a set leaves the gets to
   the slave (the environment answers a moved query point in Python). pythonfmu's per-call
   Python lists cost more than a consumer's step in a co-simulation's exchange. A slot is
   taken at fmi2Instantiate (the slave claims it from its __init__, which runs inside it,
   on the same thread) and given back at fmi2FreeInstance. */
typedef struct {
    fmi2Component component; /* NULL: free; FAST_CLAIMED while its instance is made */
    double* reals;
    const unsigned char* is_real;
    size_t count;
    double* flags; /* NULL until the slave hands its ports over */
} fast_ports;
#define FAST_SLOTS 256
#define FAST_CLAIMED ((fmi2Component)1)
static fast_ports fast[FAST_SLOTS];
static __thread int instantiating = -1;

int seamujoco_fast_slot(void)
{
    return instantiating;
}

int seamujoco_fast_ports(int slot, double* reals, const unsigned char* is_real, size_t count,
                         double* flags)
{
    if (slot < 0 || slot >= FAST_SLOTS || fast[slot].component == NULL) {
        return 0;
    }
    fast[slot].reals = reals;
    fast[slot].is_real = is_real;
    fast[slot].count = count;
    __atomic_store_n(&fast[slot].flags, flags, __ATOMIC_RELEASE);
    return 1;
}

/* the slot of an instance, -1 where it has none */
static int slot_of(fmi2Component c)
{
    for (int i = 0; c != NULL && i < FAST_SLOTS; i++) {
        if (__atomic_load_n(&fast[i].component, __ATOMIC_ACQUIRE) == c) {
            return i;
        }
    }
    return -1;
}

/* the fast ports of an instance, NULL until its slave has handed them over */
static fast_ports* fast_of(fmi2Component c)
{
    int i = slot_of(c);
    return i >= 0 && __atomic_load_n(&fast[i].flags, __ATOMIC_ACQUIRE) ? &fast[i] : NULL;
}

static int fast_refs(const fast_ports* p, const fmi2ValueReference vr[], size_t n)
{
    for (size_t i = 0; i < n; i++) {
        if (vr[i] >= p->count || !p->is_real[vr[i]]) {
            return 0;
        }
    }
    return 1;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                       fmi2Real value[])
{
    fast_ports* p = fast_of(c);
    if (p != NULL && p->flags[0] != 0.0 && !(p->flags[3] != 0.0 && p->flags[2] != 0.0)
        && fast_refs(p, vr, n)) {
        for (size_t i = 0; i < n; i++) {
            value[i] = p->reals[vr[i]];
        }
        return 0;
    }
    static fmi2Status (*target)(fmi2Component, const fmi2ValueReference*, size_t,
                                fmi2Real*) = NULL;
    if (target == NULL) {
        *(void**)(&target) = symbol("fmi2GetReal");
        if (target == NULL) {
            return 4;
        }
    }
    return target(c, vr, n, value);
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                       const fmi2Real value[])
{
    fast_ports* p = fast_of(c);
    if (p != NULL && p->flags[1] != 0.0 && fast_refs(p, vr, n)) {
        for (size_t i = 0; i < n; i++) {
            p->reals[vr[i]] = value[i];
        }
        p->flags[2] = 1.0;
        return 0;
    }
    static fmi2Status (*target)(fmi2Component, const fmi2ValueReference*, size_t,
                                const fmi2Real*) = NULL;
    if (target == NULL) {
        *(void**)(&target) = symbol("fmi2SetReal");
        if (target == NULL) {
            return 4;
        }
    }
    return target(c, vr, n, value);
}

/* the guid the host read from modelDescription.xml must be this FMU's: a binary of another
   build (or another model) is refused, as FMI 2 lets an FMU check */
fmi2Component fmi2Instantiate(fmi2String name, int type, fmi2String guid, fmi2String resources,
                              const fmi2CallbackFunctions* callbacks, fmi2Boolean visible,
                              fmi2Boolean logging)
{
    if (guid == NULL || strcmp(guid, MODEL_GUID) != 0) {
        if (callbacks != NULL && callbacks->logger != NULL) {
            callbacks->logger(callbacks->environment, name, 3, "logStatusError",
                              "seamujoco FMU: guid %s is not this FMU's %s (its "
                              "modelDescription.xml's)", guid ? guid : "(none)", MODEL_GUID);
        }
        return NULL;
    }
    static fmi2Component (*target)(fmi2String, int, fmi2String, fmi2String,
                                   const fmi2CallbackFunctions*, fmi2Boolean,
                                   fmi2Boolean) = NULL;
    if (target == NULL) {
        *(void**)(&target) = symbol("fmi2Instantiate");
        if (target == NULL) {
            if (callbacks != NULL && callbacks->logger != NULL) {
                callbacks->logger(callbacks->environment, name, 4, "logStatusFatal", "%s",
                                  failure);
            }
            return NULL;
        }
    }
    int slot = -1;
    for (int i = 0; i < FAST_SLOTS && slot < 0; i++) {
        fmi2Component none = NULL;
        if (__atomic_compare_exchange_n(&fast[i].component, &none, FAST_CLAIMED, 0,
                                        __ATOMIC_ACQ_REL, __ATOMIC_ACQUIRE)) {
            slot = i;
        }
    }
    instantiating = slot;
    fmi2Component c = target(name, type, guid, resources, callbacks, visible, logging);
    instantiating = -1;
    if (slot >= 0) {
        if (c == NULL) {
            fast[slot].flags = NULL;
        }
        __atomic_store_n(&fast[slot].component, c, __ATOMIC_RELEASE); /* NULL: free again */
    }
    return c;
}
FORWARD(fmi2Status, fmi2SetupExperiment,
        (fmi2Component c, fmi2Boolean has_tolerance, fmi2Real tolerance, fmi2Real start,
         fmi2Boolean has_stop, fmi2Real stop),
        (c, has_tolerance, tolerance, start, has_stop, stop), 4)
FORWARD(fmi2Status, fmi2EnterInitializationMode, (fmi2Component c), (c), 4)
FORWARD(fmi2Status, fmi2ExitInitializationMode, (fmi2Component c), (c), 4)
FORWARD(fmi2Status, fmi2Terminate, (fmi2Component c), (c), 4)
/* pythonfmu's reset makes the slave's Python object anew: the old one's ports are no longer
   read here, and the new one claims the same slot from its __init__ */
fmi2Status fmi2Reset(fmi2Component c)
{
    static fmi2Status (*target)(fmi2Component) = NULL;
    if (target == NULL) {
        *(void**)(&target) = symbol("fmi2Reset");
        if (target == NULL) {
            return 4;
        }
    }
    int slot = slot_of(c);
    if (slot >= 0) {
        __atomic_store_n(&fast[slot].flags, NULL, __ATOMIC_RELEASE);
    }
    instantiating = slot;
    fmi2Status status = target(c);
    instantiating = -1;
    return status;
}
FORWARD(fmi2Status, fmi2GetInteger,
        (fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer value[]),
        (c, vr, n, value), 4)
FORWARD(fmi2Status, fmi2GetBoolean,
        (fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean value[]),
        (c, vr, n, value), 4)
FORWARD(fmi2Status, fmi2GetString,
        (fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String value[]),
        (c, vr, n, value), 4)
FORWARD(fmi2Status, fmi2SetInteger,
        (fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer value[]),
        (c, vr, n, value), 4)
FORWARD(fmi2Status, fmi2SetBoolean,
        (fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean value[]),
        (c, vr, n, value), 4)
FORWARD(fmi2Status, fmi2SetString,
        (fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String value[]),
        (c, vr, n, value), 4)
FORWARD(fmi2Status, fmi2GetFMUstate, (fmi2Component c, fmi2FMUstate* state), (c, state), 4)
FORWARD(fmi2Status, fmi2SetFMUstate, (fmi2Component c, fmi2FMUstate state), (c, state), 4)
FORWARD(fmi2Status, fmi2FreeFMUstate, (fmi2Component c, fmi2FMUstate* state), (c, state), 4)
FORWARD(fmi2Status, fmi2SerializedFMUstateSize,
        (fmi2Component c, fmi2FMUstate state, size_t* size), (c, state, size), 4)
FORWARD(fmi2Status, fmi2SerializeFMUstate,
        (fmi2Component c, fmi2FMUstate state, fmi2Byte bytes[], size_t size),
        (c, state, bytes, size), 4)
FORWARD(fmi2Status, fmi2DeSerializeFMUstate,
        (fmi2Component c, const fmi2Byte bytes[], size_t size, fmi2FMUstate* state),
        (c, bytes, size, state), 4)
FORWARD(fmi2Status, fmi2GetDirectionalDerivative,
        (fmi2Component c, const fmi2ValueReference unknown[], size_t n_unknown,
         const fmi2ValueReference known[], size_t n_known, const fmi2Real dv_known[],
         fmi2Real dv_unknown[]),
        (c, unknown, n_unknown, known, n_known, dv_known, dv_unknown), 4)
FORWARD(fmi2Status, fmi2SetRealInputDerivatives,
        (fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer order[],
         const fmi2Real value[]),
        (c, vr, n, order, value), 4)
FORWARD(fmi2Status, fmi2GetRealOutputDerivatives,
        (fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer order[],
         fmi2Real value[]),
        (c, vr, n, order, value), 4)
/* seamujoco's slaves refuse a step only on an error they have logged (do_step False, a
   step they cannot take, a missing input, an exception caught); pythonfmu reports that as
   fmi2Discard (a step to retry shorter): it is fmi2Error */
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_prior_state)
{
    static fmi2Status (*target)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) = NULL;
    if (target == NULL) {
        *(void**)(&target) = symbol("fmi2DoStep");
        if (target == NULL) {
            return 4;
        }
    }
    fmi2Status status = target(c, t, h, no_prior_state);
    return status == 2 ? 3 : status;
}
FORWARD(fmi2Status, fmi2CancelStep, (fmi2Component c), (c), 4)
FORWARD(fmi2Status, fmi2GetStatus, (fmi2Component c, int kind, fmi2Status* value),
        (c, kind, value), 4)
FORWARD(fmi2Status, fmi2GetRealStatus, (fmi2Component c, int kind, fmi2Real* value),
        (c, kind, value), 4)
FORWARD(fmi2Status, fmi2GetIntegerStatus, (fmi2Component c, int kind, fmi2Integer* value),
        (c, kind, value), 4)
FORWARD(fmi2Status, fmi2GetBooleanStatus, (fmi2Component c, int kind, fmi2Boolean* value),
        (c, kind, value), 4)
FORWARD(fmi2Status, fmi2GetStringStatus, (fmi2Component c, int kind, fmi2String* value),
        (c, kind, value), 4)

void fmi2FreeInstance(fmi2Component c)
{
    static void (*target)(fmi2Component) = NULL;
    int slot = slot_of(c);
    if (slot >= 0) {
        __atomic_store_n(&fast[slot].flags, NULL, __ATOMIC_RELEASE);
        __atomic_store_n(&fast[slot].component, NULL, __ATOMIC_RELEASE);
    }
    if (target == NULL) {
        *(void**)(&target) = symbol("fmi2FreeInstance");
        if (target == NULL) {
            return;
        }
    }
    target(c);
}
