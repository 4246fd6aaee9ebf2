/* The C interface between the MuJoCo side of the hill.muscle plugin (plugin.c) and its
 * Rust side (src/ffi.rs). Python reads the columns through the same functions (ctypes).
 *
 * An instance holds the Haeufle muscles of the actuators that share one plugin instance,
 * in increasing actuator id, and per muscle the columns below (n entries each, owned by
 * the instance, valid until it is freed). */
#ifndef HILL_MUJOCO_H_
#define HILL_MUJOCO_H_

#ifdef __cplusplus
extern "C" {
#endif

typedef struct HillInstance HillInstance;

typedef struct HillColumns {
  int n;                          /* number of muscles */
  const int* actuator;            /* actuator ids */
  double* length;                 /* in: actuator_length (m) */
  double* velocity;               /* in: actuator_velocity (m/s) */
  double* ctrl;                   /* in: control after MuJoCo's ctrlrange clamp */
  double* l_ce;                   /* in: l_CE from act (m); out: the step's starting l_CE */
  double* act;                    /* in: activation state from act (unused without dynamics) */
  const double* dot_l_ce;         /* out: (l_CE(t + dt) - l_CE(t))/dt (m/s) */
  const double* dot_act;          /* out: (act(t + dt) - act(t))/dt (1/s) */
  const double* f_mtc;            /* out: F_MTC at the start of the step (N) */
  const double* q;                /* out: activity at the start of the step */
  const unsigned char* flags;     /* out: model flags of the step's evaluations */
  const unsigned char* limits;    /* out: safeguards that acted (hill-core Limits | 16) */
} HillColumns;

/* Number and names of the configuration attributes, in registration order. */
int hill_attribute_count(void);
const char* hill_attribute_name(int i);

/* The mjVERSION_HEADER of the MuJoCo headers the library was compiled against. */
int hill_mujoco_header_version(void);

/* The slot mjp_registerPlugin returned (recorded by the library's constructor; -1 if the
 * plugin was not registered). */
void hill_set_plugin_slot(int slot);
int hill_plugin_slot(void);

/* Build an instance. values: the attribute values in hill_attribute_name order (NULL or
 * empty: the default); ids, actdim: one entry per actuator; user: nuser numbers per
 * actuator, row by row. On failure return NULL, write the message (NUL-terminated) into
 * err and the failing actuator's position into *bad (-1: the instance as a whole). */
HillInstance* hill_instance_new(const char* const* values, int nvalues, int n, const int* ids,
                                const int* actdim, const double* user, int nuser, char* err,
                                int err_size, int* bad);

/* Free an instance (NULL is ignored). */
void hill_instance_free(HillInstance* instance);

/* Zero the columns (a reset mjData). */
void hill_instance_reset(HillInstance* instance);

/* Copy the columns of src into dest (instances of the same model). */
void hill_instance_copy(HillInstance* dest, const HillInstance* src);

/* The columns of an instance. */
HillColumns hill_instance_columns(HillInstance* instance);

/* Advance every muscle over dt seconds from the input columns, writing the outputs.
 * Return 0, or -1 with the message in err and the failing muscle's position in *bad. */
int hill_instance_step(HillInstance* instance, double dt, char* err, int err_size, int* bad);

#ifdef __cplusplus
}
#endif

#endif  /* HILL_MUJOCO_H_ */
