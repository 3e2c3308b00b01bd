"""r0 and rv of the Franka Panda along a joint trajectory, plotted with matplotlib.

    pip install ./crates/opspace-py matplotlib
    python examples/python/trajectory.py --out panda-trajectory.png

The trajectory moves every joint from its home angle along a sine of its own amplitude;
`arm.figures` evaluates all of its configurations at once, on every core.
"""

import argparse
import time

import numpy as np

import opspace


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="panda-trajectory.png", help="the PNG to write")
    parser.add_argument("--steps", type=int, default=2000, help="configurations along it")
    args = parser.parse_args()

    arm = opspace.preset("franka-panda")
    t = np.linspace(0.0, 4.0, args.steps)  # s
    lo, hi = arm.joint_ranges[:, 0], arm.joint_ranges[:, 1]
    amplitude = 0.35 * (hi - lo) / 2
    phase = np.arange(arm.dof)
    q = arm.home + amplitude * np.sin(2 * np.pi * t[:, None] / 4.0 + phase)
    q = np.clip(q, lo, hi)

    start = time.perf_counter()
    f = arm.figures(q)
    seconds = time.perf_counter() - start
    print(f"{len(t)} configurations in {seconds * 1e3:.1f} ms ({seconds / len(t) * 1e6:.2f} µs each)")
    worst = int(np.nanargmin(f["iso_accel_zero"]))
    print(f"weakest point: t = {t[worst]:.2f} s, r0 = {f['iso_accel_zero'][worst]:.2f} m/s²")
    print(f"one configuration in full there: {arm.analyze(q[worst])}")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 4), layout="constrained")
    ax.plot(t, f["iso_accel_zero"], label="r0 (zero velocity)", color="#5078dc")
    ax.plot(t, f["iso_accel_max_speed"], label="rv (maximum velocities)", color="#eb8c28")
    ax.axvline(t[worst], color="#888", linestyle="--", linewidth=1)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("isotropic acceleration (m/s²)")
    ax.set_title("Franka Panda along a joint trajectory: what the tool can do in every direction")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
