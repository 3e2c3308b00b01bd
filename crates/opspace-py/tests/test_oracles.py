"""The package against independent derivations: the CLI's eval on every preset (the same
core through another door), Pinocchio's A, J and g on the Panda (the committed fixture of
scripts/pinocchio-fixtures.py), and pycapacity's acceleration polytope through
Pinocchio's model."""

import json
import subprocess

import numpy as np
import pytest

import opspace
from conftest import FIXTURES, PANDA_URDF

# The CLI's keys that the package carries under the same name (`lambda` is `lam`).
SCALARS = [
    "iso_accel_zero", "iso_accel_max_speed", "norm_e_zero", "cond_e_zero", "norm_e_max_speed",
    "cond_e_max_speed", "local_cost", "weight", "iso_force", "kinematic_isotropy",
    "sigma_min_zero", "sigma_min_max_speed",
]
ARRAYS = [
    "jacobian", "mass_matrix", "gravity_torque", "e", "e_zero", "e_max_speed", "gamma_zero",
    "gamma_max_speed", "jdot_qdot",
]


def close(got, want, what, rel=1e-9):
    if want is None:
        assert got is None, what
        return
    got, want = np.asarray(got, float), np.asarray(want, float)
    assert got.shape == want.shape, (what, got.shape, want.shape)
    scale = max(np.abs(want).max(initial=0.0), 1e-12)
    assert np.abs(got - want).max(initial=0.0) <= rel * scale, what


def same_vertices(got, want, what, rel=1e-7):
    got, want = np.asarray(got, float), np.asarray(want, float)
    scale = np.abs(want).max()
    for w in want:
        assert np.min(np.abs(got - w).max(axis=1)) <= rel * scale, (what, w)
    for g in got:
        assert np.min(np.abs(want - g).max(axis=1)) <= rel * scale, (what, g)


@pytest.mark.parametrize("name", opspace.preset_names())
def test_every_preset_agrees_with_the_clis_eval(cli, name):
    arm = opspace.preset(name)
    rng = np.random.default_rng(len(name))
    lo, hi = arm.joint_ranges[:, 0], arm.joint_ranges[:, 1]
    for q in [arm.home, lo + (hi - lo) * (0.2 + 0.6 * rng.random(arm.dof))]:
        text = ",".join(repr(float(v)) for v in q)
        out = subprocess.run(
            [str(cli), "eval", f"preset:{name}", "--q", text], capture_output=True, text=True, check=True
        ).stdout
        want = json.loads(out)
        got = arm.analyze(q)
        for key in SCALARS:
            w = want[key]
            g = getattr(got, key)
            if w is None:
                assert g is None, (name, key)
            else:
                assert g == pytest.approx(w, rel=1e-9, abs=1e-12), (name, key)
        for key in ARRAYS:
            close(getattr(got, key), want[key], (name, key))
        close(got.lam, want["lambda"], (name, "lambda"))
        same_vertices(got.polytope_zero, want["polytope_zero"], (name, "polytope_zero"))
        if want["force_polytope"]:
            same_vertices(got.force_polytope, want["force_polytope"], (name, "force_polytope"))


def panda_samples():
    return json.loads((FIXTURES / "pinocchio-panda.json").read_text())["samples"]


def test_the_panda_matches_pinocchios_mass_matrix_jacobian_and_gravity():
    arm = opspace.load(PANDA_URDF, tip="panda_hand_tcp")
    for i, s in enumerate(panda_samples()):
        a = arm.analyze(s["q"])
        close(a.mass_matrix, s["mass_matrix"], ("A", i))
        close(a.gravity_torque, s["gravity_torque"], ("g", i))
        close(a.jacobian, np.asarray(s["jacobian"])[:3], ("J", i))
        close(a.tool_in_base, s["tool_in_base"], ("tool", i))


def test_the_acceleration_polytope_is_pycapacitys_through_pinocchios_model():
    robot = pytest.importorskip("pycapacity.robot")
    arm = opspace.load(PANDA_URDF, tip="panda_hand_tcp")
    effort = np.array(json.loads(arm.to_json())["joints"][0]["actuator"]["peak_torque"])
    peaks = np.array([j["actuator"]["peak_torque"] for j in json.loads(arm.to_json())["joints"]])
    assert peaks[0] == effort
    for i, s in enumerate(panda_samples()):
        J = np.asarray(s["jacobian"])[:3]
        M = np.asarray(s["mass_matrix"])
        g = np.asarray(s["gravity_torque"])
        a = arm.analyze(s["q"])
        # With the gravity bias: {J M⁻¹ (τ − g) : −Γ̄ ≤ τ ≤ Γ̄}, the paper's Fig. 3 set.
        biased = robot.acceleration_polytope(J, M, peaks, -peaks, t_bias=g)
        same_vertices(a.polytope_gravity_biased, biased.vertices.T, ("biased", i), rel=1e-6)
        # Without: the torque available after gravity, ±γ0, the symmetric D_a0 of r0.
        gamma = np.asarray(a.gamma_zero)
        sym = robot.acceleration_polytope(J, M, gamma, -gamma)
        same_vertices(a.polytope_zero, sym.vertices.T, ("D_a0", i), rel=1e-6)
        # r0 is the origin's distance to the nearest facet of the half-space form H x ≤ d.
        distance = np.min(sym.d.ravel() / np.linalg.norm(sym.H, axis=1))
        assert a.iso_accel_zero == pytest.approx(distance, rel=1e-6), i


def test_the_capability_map_is_the_clis(cli, tmp_path):
    arm = opspace.preset("franka-panda")
    got = arm.capability(voxel=0.1, samples=1 << 14, seed=3)
    out = tmp_path / "cap.csv"
    subprocess.run(
        [str(cli), "capability", "preset:franka-panda", "--voxel", "0.1", "--samples", str(1 << 14),
         "--seed", "3", "--out", str(out)],
        capture_output=True, text=True, check=True,
    )
    want = np.genfromtxt(out, delimiter=",", names=True)
    assert len(want) == len(got["count"]) > 10
    close(got["centre"], np.column_stack([want["x"], want["y"], want["z"]]), "centre")
    close(got["count"], want["count"], "count")
    for key in ["best_iso_accel_zero", "mean_iso_accel_max_speed", "worst_iso_force", "orientation_index"]:
        close(got[key], want[key], key)
    close(got["best_q"], np.column_stack([want[f"best_q{j}"] for j in range(1, 8)]), "best_q")
