"""Per-step overhead of hill.mujoco.MuscleSet on top of mj_step (README "Use in MuJoCo").

Usage: python benches/mujoco_overhead.py [STEPS]
Models: the site elbow (2 muscles) and 25 independent site elbows in one model (50
muscles). For each: the median over 5 repeats of the process CPU time per step (less sensitive than
wall time to other processes on a loaded machine) of a bare
mj_step loop (ctrl held) and of MuscleSet.step; the overhead is their difference.
"""

from __future__ import annotations

import math
import re
import statistics
import sys
import time

import mujoco

import hill
import hill.mujoco as hm


def many_elbows(n: int) -> str:
    """n copies of the site elbow in one model, with suffixed names."""
    xml = hm.site_elbow_xml()
    world = re.search(r"<worldbody>(.*)</worldbody>", xml, re.S).group(1)  # type: ignore[union-attr]
    tendon = re.search(r"<tendon>(.*)</tendon>", xml, re.S).group(1)  # type: ignore[union-attr]
    act = re.search(r"<actuator>(.*)</actuator>", xml, re.S).group(1)  # type: ignore[union-attr]
    names = (
        "flexor_origin",
        "extensor_origin",
        "flexor_insertion",
        "extensor_insertion",
        "forearm",
        "elbow",
        "flexor",
        "extensor",
    )

    def suffix(text: str, i: int) -> str:
        return re.sub(r'"(' + "|".join(names) + r')"', lambda m: f'"{m.group(1)}_{i}"', text)

    head = xml[: xml.index("<worldbody>")]
    return (
        head
        + "<worldbody>"
        + "".join(suffix(world, i) for i in range(n))
        + "</worldbody><tendon>"
        + "".join(suffix(tendon, i) for i in range(n))
        + "</tendon><actuator>"
        + "".join(suffix(act, i) for i in range(n))
        + "</actuator></mujoco>"
    )


def per_step(fn, steps: int) -> float:
    times = []
    for _ in range(5):
        start = time.process_time()
        for _ in range(steps):
            fn()
        times.append((time.process_time() - start) / steps)
    return statistics.median(times)


def bench(n_elbows: int, steps: int) -> None:
    xml = hm.site_elbow_xml() if n_elbows == 1 else many_elbows(n_elbows)
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    sfx = [""] if n_elbows == 1 else [f"_{i}" for i in range(n_elbows)]
    params = {}
    q = {}
    for s in sfx:
        params["flexor" + s], q["flexor" + s] = hill.Params.flexor_2014(), 0.66
        params["extensor" + s], q["extensor" + s] = hill.Params.extensor_2014(), 0.12
    muscles = hm.MuscleSet(model, params)
    data.qpos[:] = math.radians(45)
    muscles.reset(data, q=q)
    q_arr = [q[n] for n in muscles.names]
    bare = per_step(lambda: mujoco.mj_step(model, data), steps)
    data.qpos[:] = math.radians(45)
    data.qvel[:] = 0
    muscles.reset(data, q=q)
    coupled = per_step(lambda: muscles.step(data, q_arr), steps)
    print(
        f"{len(muscles):3d} muscles: mj_step {bare * 1e6:7.2f} us, MuscleSet.step {coupled * 1e6:7.2f} us, "
        f"overhead {(coupled - bare) * 1e6:6.2f} us/step (q as array)"
    )


if __name__ == "__main__":
    steps = int(sys.argv[1]) if len(sys.argv) > 1 else 2000
    bench(1, steps)
    bench(25, steps)
