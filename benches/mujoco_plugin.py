"""Per-step cost of MuJoCo with its own muscles against the same model converted to hill
muscles (the hill.muscle plugin), and the plugin's own share.

Usage: python benches/mujoco_plugin.py [--muscles 6 80 200] [--steps 2000] [--repeats 15]

For each size the planar-arm model (hill._mujoco_models, Euler, dt = 1 ms) runs with
MuJoCo's native <muscle> actuators and converted by hill.mujoco.convert with
activation="first-order" (MuJoCo's own muscle activation dynamics, so both models carry
the same activation state), in the same process, alternating, from the same start with the
same random excitations. Reported: the median wall time per mj_step over the repeats, their
ratio, and the median time of the plugin's muscle step itself (hill_instance_step: the
bank's SDIRK step of every muscle, called through ctypes on the instance's last inputs,
the ctypes call's own cost subtracted). Not a test: timings depend on the machine (on a
shared machine, run it at a quiet moment and compare within one run).
"""

from __future__ import annotations

import argparse
import ctypes
import statistics
import time
from typing import Any

import mujoco
import numpy as np

import hill.mujoco as hm
from hill import _mujoco_plugin


def _per_step(model: Any, data: Any, controls: np.ndarray) -> float:
    """Seconds per mj_step over the rows of `controls`, from the model's initial state."""
    mujoco.mj_resetData(model, data)
    start = time.perf_counter()
    for u in controls:
        data.ctrl[:] = u
        mujoco.mj_step(model, data)
    return (time.perf_counter() - start) / len(controls)


def _bank_step(model: Any, data: Any, calls: int) -> float:
    """Seconds per hill_instance_step of the model's instance, minus the ctypes overhead."""
    lib = _mujoco_plugin.load()
    lib.hill_instance_step.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_char_p, ctypes.c_int, ctypes.c_void_p]
    lib.hill_instance_step.restype = ctypes.c_int
    lib.hill_plugin_slot.restype = ctypes.c_int
    instance = int(data.plugin_data[0])
    err = ctypes.create_string_buffer(512)
    dt = float(model.opt.timestep)
    start = time.perf_counter()
    for _ in range(calls):
        if lib.hill_instance_step(instance, dt, err, 512, None):
            raise RuntimeError(err.value.decode())
    total = time.perf_counter() - start
    start = time.perf_counter()
    for _ in range(calls):
        lib.hill_plugin_slot()
    return (total - (time.perf_counter() - start)) / calls


def bench(n: int, steps: int, repeats: int) -> dict[str, float]:
    xml = hm.planar_arms_xml(n, lengthrange="sampled")
    native = mujoco.MjModel.from_xml_string(xml)
    hill_model = hm.convert(xml, activation="first-order").compile()
    datas = mujoco.MjData(native), mujoco.MjData(hill_model)
    controls = np.random.default_rng(n).uniform(0.0, 1.0, (steps, n))
    times: dict[str, list[float]] = {"native": [], "hill": [], "bank": []}
    _per_step(native, datas[0], controls[:100])  # warm up both
    _per_step(hill_model, datas[1], controls[:100])
    for _ in range(repeats):
        times["native"].append(_per_step(native, datas[0], controls))
        times["hill"].append(_per_step(hill_model, datas[1], controls))
        times["bank"].append(_bank_step(hill_model, datas[1], steps))
    med = {k: statistics.median(v) for k, v in times.items()}
    return {"native_us": 1e6 * med["native"], "hill_us": 1e6 * med["hill"], "bank_us": 1e6 * med["bank"]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--muscles", type=int, nargs="+", default=[6, 80, 200])
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--repeats", type=int, default=15)
    args = parser.parse_args()
    print(f"MuJoCo {mujoco.__version__}, Euler dt = 1 ms, {args.steps} steps x {args.repeats} repeats, medians")
    print(
        f"{'muscles':>8} {'native (us/step)':>17} {'hill (us/step)':>15} {'ratio':>6} "
        f"{'bank step (us)':>15} {'bank share':>10}"
    )
    for n in args.muscles:
        r = bench(n, args.steps, args.repeats)
        print(
            f"{n:>8} {r['native_us']:>17.2f} {r['hill_us']:>15.2f} {r['hill_us'] / r['native_us']:>6.2f} "
            f"{r['bank_us']:>15.2f} {r['bank_us'] / r['hill_us']:>9.0%}"
        )


if __name__ == "__main__":
    main()
