/* The MuJoCo side of the hill.muscle actuator plugin: registration and the callbacks of
 * mjpPlugin (mjplugin.h), compiled against the MuJoCo headers in ../mujoco/include.
 *
 * This file only moves numbers between mjModel/mjData and the columns of an instance
 * (hill_mujoco.h); the muscles are advanced on the Rust side by hill-core's muscle bank.
 * Per actuator the plugin reads actuator_length, actuator_velocity, ctrl (clamped to
 * ctrlrange as MuJoCo clamps it) and its act entries (l_CE, then the activation state),
 * and writes act_dot, the starting l_CE back into act, and actuator_force = -F_MTC. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mujoco/mujoco.h>

#include "hill_mujoco.h"

#define HILL_PLUGIN_NAME "hill.muscle"
#define HILL_MAX_ATTRIBUTES 64
#define HILL_MESSAGE_SIZE 1024

/* Attribute names handed to mjp_registerPlugin (which copies them). */
static const char* hill_attributes[HILL_MAX_ATTRIBUTES];

/* Write "instance 'name'" (or "instance #id") into buf. */
static void hill_instance_label(const mjModel* m, int instance, char* buf, size_t size) {
  const char* name = mj_id2name(m, mjOBJ_PLUGIN, instance);
  if (name && name[0]) {
    snprintf(buf, size, "instance '%s'", name);
  } else {
    snprintf(buf, size, "instance #%d", instance);
  }
}

/* Write "actuator 'name'" (or "actuator #id") into buf. */
static void hill_actuator_label(const mjModel* m, int id, char* buf, size_t size) {
  const char* name = mj_id2name(m, mjOBJ_ACTUATOR, id);
  if (name && name[0]) {
    snprintf(buf, size, "actuator '%s'", name);
  } else {
    snprintf(buf, size, "actuator #%d", id);
  }
}

/* Raise a MuJoCo error naming the plugin, the instance and (if id >= 0) the actuator. */
static void hill_fail(const mjModel* m, int instance, int id, const char* what) {
  char label[256], actuator[256] = "", message[HILL_MESSAGE_SIZE + 600];
  hill_instance_label(m, instance, label, sizeof label);
  if (id >= 0) {
    char name[240];
    hill_actuator_label(m, id, name, sizeof name);
    snprintf(actuator, sizeof actuator, ", %s", name);
  }
  snprintf(message, sizeof message, HILL_PLUGIN_NAME " %s%s: %s", label, actuator, what);
  mju_error("%s", message);
}

/* The name of a transmission type, as the MJCF attribute that selects it. */
static const char* hill_transmission(int trntype) {
  switch (trntype) {
    case mjTRN_JOINT: return "joint";
    case mjTRN_JOINTINPARENT: return "jointinparent";
    case mjTRN_SLIDERCRANK: return "cranksite";
    case mjTRN_SITE: return "site";
    case mjTRN_BODY: return "body";
    default: return "another transmission";
  }
}

/* Check what the plugin needs of actuator i; return 0, or 1 with the reason in why. */
static int hill_check_actuator(const mjModel* m, int i, char* why, size_t size) {
  if (m->actuator_trntype[i] != mjTRN_TENDON) {
    snprintf(why, size, "a hill muscle must act on a tendon (tendon=\"...\"), not through %s",
             hill_transmission(m->actuator_trntype[i]));
    return 1;
  }
  mjtNum gear = m->actuator_gear[6 * m->actuator_outadr[i]];
  if (!(gear > 0) || gear != gear) {
    snprintf(why, size, "gear = %g: must be > 0 (l_MTC = gear * tendon length)", gear);
    return 1;
  }
  if (m->actuator_dyntype[i] != mjDYN_NONE) {
    snprintf(why, size, "dyntype must be none (the plugin integrates the muscle state in act)");
    return 1;
  }
  if (m->actuator_actlimited[i]) {
    snprintf(why, size, "actlimited must be false (act holds l_CE)");
    return 1;
  }
  if (m->actuator_ctrlnum[i] != 1 || m->actuator_outnum[i] != 1) {
    snprintf(why, size, "needs one control and one force output, has %d and %d",
             m->actuator_ctrlnum[i], m->actuator_outnum[i]);
    return 1;
  }
  return 0;
}

/* Gather the instance's actuators and configuration and build its muscles. */
static int hill_init(const mjModel* m, mjData* d, int instance) {
  char why[HILL_MESSAGE_SIZE] = "";
  int n = 0, nuser = (int)m->nuser_actuator;
  for (int i = 0; i < m->nactuator; i++) {
    n += m->actuator_plugin[i] == instance;
  }
  size_t rows = n > 0 ? (size_t)n : 1, cols = nuser > 0 ? (size_t)nuser : 1;
  int* ids = calloc(rows, sizeof(int));
  int* actdim = calloc(rows, sizeof(int));
  double* user = calloc(rows * cols, sizeof(double));
  if (!ids || !actdim || !user) {
    free(ids);
    free(actdim);
    free(user);
    hill_fail(m, instance, -1, "out of memory");
    return -1;
  }
  int k = 0, bad_id = -1;
  for (int i = 0; i < m->nactuator && bad_id < 0; i++) {
    if (m->actuator_plugin[i] != instance) {
      continue;
    }
    if (hill_check_actuator(m, i, why, sizeof why)) {
      bad_id = i;
      break;
    }
    ids[k] = i;
    actdim[k] = m->actuator_actnum[i];
    for (int j = 0; j < nuser; j++) {
      user[k * nuser + j] = m->actuator_user[i * nuser + j];
    }
    k++;
  }
  HillInstance* h = NULL;
  if (bad_id < 0) {
    const char* values[HILL_MAX_ATTRIBUTES];
    int nattr = hill_attribute_count();
    for (int a = 0; a < nattr; a++) {
      values[a] = mj_getPluginConfig(m, instance, hill_attributes[a]);
    }
    int bad = -1;
    h = hill_instance_new(values, nattr, n, ids, actdim, user, nuser, why, sizeof why, &bad);
    if (!h && bad >= 0) {
      bad_id = ids[bad];
    }
  }
  free(ids);
  free(actdim);
  free(user);
  if (!h) {
    hill_fail(m, instance, bad_id, why);
    return -1;
  }
  d->plugin_data[instance] = (uintptr_t)h;
  return 0;
}

static void hill_destroy(mjData* d, int instance) {
  hill_instance_free((HillInstance*)d->plugin_data[instance]);
  d->plugin_data[instance] = 0;
}

static void hill_copy(mjData* dest, const mjModel* m, const mjData* src, int instance) {
  if (!dest->plugin_data[instance] && hill_init(m, dest, instance) < 0) {
    return;
  }
  hill_instance_copy((HillInstance*)dest->plugin_data[instance],
                     (const HillInstance*)src->plugin_data[instance]);
}

static void hill_reset(const mjModel* m, mjtNum* plugin_state, void* plugin_data, int instance) {
  (void)m;
  (void)plugin_state;
  (void)instance;
  hill_instance_reset((HillInstance*)plugin_data);
}

/* The plugin keeps its state in act; it has no plugin_state. */
static int hill_nstate(const mjModel* m, int instance) {
  (void)m;
  (void)instance;
  return 0;
}

/* Advance the muscles over m->opt.timestep: act_dot lands MuJoCo's update of act on the
 * bank's step; an l_CE of 0 in act starts from the static equilibrium. */
static void hill_act_dot(const mjModel* m, mjData* d, int instance) {
  HillInstance* h = (HillInstance*)d->plugin_data[instance];
  HillColumns c = hill_instance_columns(h);
  int clamp = !mjDISABLED(mjDSBL_CLAMPCTRL);
  for (int k = 0; k < c.n; k++) {
    int i = c.actuator[k], out = m->actuator_outadr[i], u = m->actuator_ctrladr[i];
    int a = m->actuator_actadr[i];
    mjtNum ctrl = d->ctrl[u];
    if (m->actuator_delay[i] > 0) {
      mjtNum delayed = 0;
      const mjtNum* p = mj_readCtrl(m, d, i, d->time, &delayed, -1);
      ctrl = p ? *p : delayed;
    }
    if (clamp && m->actuator_ctrllimited[u]) {
      ctrl = mju_clip(ctrl, m->actuator_ctrlrange[2 * u], m->actuator_ctrlrange[2 * u + 1]);
    }
    c.length[k] = d->actuator_length[out];
    c.velocity[k] = d->actuator_velocity[out];
    c.ctrl[k] = ctrl;
    c.l_ce[k] = d->act[a];
    c.act[k] = m->actuator_actnum[i] > 1 ? d->act[a + 1] : 0;
  }
  char why[HILL_MESSAGE_SIZE] = "";
  int bad = -1;
  if (hill_instance_step(h, m->opt.timestep, why, sizeof why, &bad)) {
    hill_fail(m, instance, bad >= 0 && bad < c.n ? c.actuator[bad] : -1, why);
    return;
  }
  for (int k = 0; k < c.n; k++) {
    int i = c.actuator[k], a = m->actuator_actadr[i];
    d->act[a] = c.l_ce[k];
    d->act_dot[a] = c.dot_l_ce[k];
    if (m->actuator_actnum[i] > 1) {
      d->act_dot[a + 1] = c.dot_act[k];
    }
  }
}

/* Apply each tension over the step: actuator_force = -F_MTC at its start. */
static void hill_compute(const mjModel* m, mjData* d, int instance, int capability_bit) {
  (void)capability_bit;
  HillColumns c = hill_instance_columns((HillInstance*)d->plugin_data[instance]);
  for (int k = 0; k < c.n; k++) {
    d->actuator_force[m->actuator_outadr[c.actuator[k]]] = -c.f_mtc[k];
  }
}

mjPLUGIN_LIB_INIT(hill_muscle) {
  int header = mjVERSION_HEADER, library = mj_version();
  if (library / 1000 != header / 1000) {
    mju_warning(HILL_PLUGIN_NAME " was compiled against the MuJoCo %d.%d.%d headers and needs "
                "MuJoCo %d.%d.x, but this MuJoCo is %s: the plugin is not registered",
                header / 1000000, header / 1000 % 1000, header % 1000, header / 1000000,
                header / 1000 % 1000, mj_versionString());
    return;
  }
  int nattr = hill_attribute_count();
  if (nattr > HILL_MAX_ATTRIBUTES) {
    mju_warning(HILL_PLUGIN_NAME ": %d attributes exceed %d", nattr, HILL_MAX_ATTRIBUTES);
    return;
  }
  for (int a = 0; a < nattr; a++) {
    hill_attributes[a] = hill_attribute_name(a);
  }
  mjpPlugin plugin;
  mjp_defaultPlugin(&plugin);
  plugin.name = HILL_PLUGIN_NAME;
  plugin.capabilityflags = mjPLUGIN_ACTUATOR;
  plugin.nattribute = nattr;
  plugin.attributes = hill_attributes;
  plugin.nstate = hill_nstate;
  plugin.init = hill_init;
  plugin.destroy = hill_destroy;
  plugin.copy = hill_copy;
  plugin.reset = hill_reset;
  plugin.compute = hill_compute;
  plugin.actuator_act_dot = hill_act_dot;
  hill_set_plugin_slot(mjp_registerPlugin(&plugin));
}
