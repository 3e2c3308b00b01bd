"""The Panda's acceleration polytope by pycapacity and by opspace, on the same
configurations, with both timings.

    pip install ./crates/opspace-py pycapacity
    python examples/python/pycapacity_comparison.py [--configurations 100000] [--pycapacity 1000]

pycapacity computes one polytope from J, M and the torque limits (here opspace's own J and
A, which the tests check against Pinocchio); opspace computes r0 and rv, the whole
analysis of the paper, for every configuration at once. The radius of the largest
origin-centred ball in pycapacity's polytope (its half-space form H x ≤ d) is r0.
"""

import argparse
import time

import numpy as np

import opspace


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configurations", type=int, default=100_000)
    parser.add_argument("--pycapacity", type=int, default=1000, help="of them, for pycapacity")
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()

    from pycapacity.robot import acceleration_polytope

    arm = opspace.preset("franka-panda")
    rng = np.random.default_rng(1)
    lo, hi = arm.joint_ranges[:, 0], arm.joint_ranges[:, 1]
    q = lo + (hi - lo) * rng.random((args.configurations, arm.dof))

    best = np.inf
    for _ in range(args.repeats):
        start = time.perf_counter()
        f = arm.figures(q)
        best = min(best, time.perf_counter() - start)
    print(
        f"opspace arm.figures: {args.configurations} configurations in {best:.3f} s "
        f"({best / args.configurations * 1e6:.2f} µs each; best of {args.repeats})"
    )

    k = min(args.pycapacity, args.configurations)
    models = [arm.analyze(qi) for qi in q[:k]]
    start = time.perf_counter()
    polytopes = [
        acceleration_polytope(a.jacobian, a.mass_matrix, a.gamma_zero, -a.gamma_zero) for a in models
    ]
    seconds = time.perf_counter() - start
    print(
        f"pycapacity acceleration_polytope: {k} of them in {seconds:.3f} s "
        f"({seconds / k * 1e3:.2f} ms each)"
    )
    worst = 0.0
    for a, p, r0 in zip(models, polytopes, f["iso_accel_zero"][:k]):
        radius = np.min(p.d.ravel() / np.linalg.norm(p.H, axis=1))
        worst = max(worst, abs(radius - r0) / max(r0, 1e-12))
        assert abs(a.iso_accel_zero - r0) <= 1e-9 * max(r0, 1.0)
    print(f"r0 against pycapacity's nearest facet: largest relative difference {worst:.1e}")
    print(f"speed-up per configuration: {seconds / k / (best / args.configurations):.0f}x")


if __name__ == "__main__":
    main()
