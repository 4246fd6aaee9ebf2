/* Step a MuJoCo model with Haeufle muscles (the hill.muscle actuator plugin) from C.
 *
 *   step_converted PLUGIN_LIBRARY MODEL_XML [STEPS [CTRL]]
 *
 * PLUGIN_LIBRARY is hill's libhill_mujoco.so (python -c "import hill.mujoco as hm;
 * print(hm.plugin_library())"); MODEL_XML an MJCF with hill.muscle actuators, e.g. written
 * by hill.mujoco.convert(...).to_xml(). Every control is held at CTRL (default 0.5) for
 * STEPS steps (default 1000); the program prints the time, qpos, act and actuator_force at
 * the end, one number per line (%.17g), so that runs can be compared bit for bit.
 *
 * Build against the MuJoCo wheel (scripts/mujoco-c-example does this):
 *   cc -std=c11 -I<mujoco>/include step_converted.c <mujoco>/libmujoco.so.4.2.0 \
 *      -Wl,-rpath,<mujoco> -o step_converted
 */
#include <stdio.h>
#include <stdlib.h>

#include <mujoco/mujoco.h>

static void print_vector(const char* name, const mjtNum* v, int n) {
  for (int i = 0; i < n; i++) {
    printf("%s[%d] %.17g\n", name, i, v[i]);
  }
}

int main(int argc, char** argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: %s PLUGIN_LIBRARY MODEL_XML [STEPS [CTRL]]\n", argv[0]);
    return 2;
  }
  int steps = argc > 3 ? atoi(argv[3]) : 1000;
  double ctrl = argc > 4 ? atof(argv[4]) : 0.5;

  /* Registers hill.muscle with MuJoCo (an error here ends the program with a message). */
  mj_loadPluginLibrary(argv[1]);

  char error[1000] = "";
  mjModel* m = mj_loadXML(argv[2], NULL, error, sizeof error);
  if (!m) {
    fprintf(stderr, "could not load %s: %s\n", argv[2], error);
    return 1;
  }
  mjData* d = mj_makeData(m);
  for (int i = 0; i < m->nu; i++) {
    d->ctrl[i] = ctrl;
  }
  /* After mj_makeData every hill muscle's l_CE (its first act entry) is 0: the first step
   * starts it from the static equilibrium for the current pose and activity. */
  for (int k = 0; k < steps; k++) {
    mj_step(m, d);
  }
  printf("time %.17g\n", d->time);
  print_vector("qpos", d->qpos, m->nq);
  print_vector("act", d->act, m->na);
  print_vector("actuator_force", d->actuator_force, m->nu);

  mj_deleteData(d);
  mj_deleteModel(m);
  return 0;
}
