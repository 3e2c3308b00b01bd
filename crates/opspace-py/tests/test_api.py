"""The package's surface: loading, shapes, errors as ValueError naming the field."""

import json

import numpy as np
import pytest

import opspace
from conftest import PANDA_URDF, ROOT


def test_every_preset_loads_and_round_trips_through_json():
    for name in opspace.preset_names():
        arm = opspace.preset(name)
        again = opspace.from_json(arm.to_json())
        assert again.to_json() == arm.to_json()
        assert arm.home.shape == (arm.dof,)
        assert arm.joint_ranges.shape == (arm.dof, 2)
        assert len(arm.joint_names) == arm.dof


def test_an_analysis_has_numpy_arrays_of_the_task_and_joint_shapes():
    arm = opspace.preset("franka-panda")
    a = arm.analyze(arm.home)
    m, n = arm.task_dim, arm.dof
    assert a.jacobian.shape == (m, n) and a.jacobian.dtype == np.float64
    assert a.mass_matrix.shape == (n, n)
    assert a.lam.shape == (m, m)
    assert a.e_zero.shape == (m, n) and a.e_max_speed.shape == (m, n)
    assert a.gamma_zero.shape == (n,) and a.gamma_max_speed.shape == (n,)
    assert a.polytope_zero.shape[1] == m and a.polytope_zero.shape[0] >= 2 * m
    assert a.force_polytope.shape[1] == m
    assert a.tool_in_base.shape == (3,) and a.tool_rotation.shape == (3, 3)
    assert isinstance(a.iso_accel_zero, float) and a.iso_accel_zero > 0
    assert set(a.to_dict()) >= {"iso_accel_zero", "iso_accel_max_speed", "jacobian", "lam"}
    assert "iso_accel_zero" in dir(a)
    # A list is as good as an array; the velocity term appears with qd.
    b = arm.analyze(list(arm.home), qd=np.full(n, 0.5))
    assert np.allclose(b.q, a.q) and np.abs(b.jdot_qdot).max() > 0


def test_a_wrong_q_is_a_value_error_naming_q():
    arm = opspace.preset("ur5")
    with pytest.raises(ValueError, match=r"^q: expected 6 values"):
        arm.analyze([0.0, 0.0])
    with pytest.raises(ValueError, match=r"^qd"):
        arm.analyze(arm.home, qd=[1.0])
    with pytest.raises(ValueError, match=r"^Q: each row is a configuration of 6 joints"):
        arm.figures(np.zeros((4, 5)))
    with pytest.raises(ValueError, match=r"preset: \"nope\" is none of"):
        opspace.preset("nope")
    with pytest.raises(ValueError, match=r"^samples"):
        arm.summary(samples=0)


def test_bad_files_are_value_errors_naming_the_field_and_the_file(tmp_path):
    design = json.loads(opspace.preset("khatib-burdick-1986-initial").to_json())
    design["links"][0]["mass"] = -1.0
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(design))
    with pytest.raises(ValueError, match=r"^links\[0\]\.mass: .*\(in .*bad\.json\)$"):
        opspace.load(bad)
    with pytest.raises(ValueError, match=r"^links\[0\]\.mass: .*\(in .*bad\.json\)$"):
        opspace.load_design(bad)
    good = tmp_path / "good.json"
    design["links"][0]["mass"] = 12.5
    good.write_text(json.dumps(design))
    assert opspace.load_design(good).dof == 2
    with pytest.raises(ValueError, match=r"^tip: unknown link \"nohand\""):
        opspace.load(PANDA_URDF, tip="nohand")
    with pytest.raises(ValueError, match=r"^path: cannot read"):
        opspace.load(tmp_path / "missing.json")


def test_a_urdf_loads_with_its_tip_and_task():
    arm = opspace.load(PANDA_URDF, tip="panda_hand_tcp", task="pose", angular_weight=0.5)
    assert (arm.dof, arm.task_dim) == (7, 6)
    a = arm.analyze(arm.home)
    assert a.jacobian.shape == (6, 7)


def test_figures_of_many_configurations_are_each_ones_analysis():
    arm = opspace.preset("ur5")
    rng = np.random.default_rng(3)
    lo, hi = arm.joint_ranges[:, 0], arm.joint_ranges[:, 1]
    q = lo + (hi - lo) * rng.random((600, arm.dof))
    f = arm.figures(q)
    assert f["iso_accel_zero"].shape == (600,) and f["refused"].dtype == bool
    for i in range(0, 600, 97):
        a = arm.analyze(q[i])
        for key in ["iso_accel_zero", "iso_accel_max_speed", "norm_e_zero", "local_cost", "iso_force"]:
            want = getattr(a, key)
            assert f[key][i] == pytest.approx(want, rel=1e-9, abs=1e-12), (key, i)
    # At a singular configuration ‖Ev‖ and κ are undefined: NaN, as eval's None.
    s = arm.figures(np.zeros((1, arm.dof)))
    one = arm.analyze(np.zeros(arm.dof))
    if one.norm_e_max_speed is None:
        assert np.isnan(s["norm_e_max_speed"][0])


def test_the_summary_is_the_clis_default():
    s = opspace.preset("franka-panda").summary()
    assert s["samples"] == opspace.DEFAULT_SAMPLES == 16384
    assert 0 < s["standard_error"]["mean_iso_accel_zero"] < 0.01 * s["mean_iso_accel_zero"]


def test_a_map_is_the_figures_of_its_cells():
    arm = opspace.preset("franka-panda")
    m = arm.map(joints=(2, 4), grid=(7, 5))
    assert m["x"].shape == (7,) and m["y"].shape == (5,)
    assert m["iso_accel_zero"].shape == (5, 7)
    for iy in [0, 4]:
        for ix in [0, 3, 6]:
            q = m["at"].copy()
            q[1], q[3] = m["x"][ix], m["y"][iy]
            want = arm.analyze(q).iso_accel_zero
            assert m["iso_accel_zero"][iy, ix] == pytest.approx(want, rel=1e-9)
    with pytest.raises(ValueError, match=r"^joints: \(1, 9\)"):
        arm.map(joints=(1, 9))


@pytest.mark.parametrize("name", ["khatib-burdick-1986-initial", "ur5"])
def test_optimize_returns_a_better_arm_within_the_budget(name):
    arm = opspace.preset(name)
    budget = json_sum_peak(arm)
    better, report = opspace.optimize(arm, torque_budget=budget, max_iterations=30, restarts=0)
    assert isinstance(better, opspace.Arm) and better.dof == arm.dof
    gain = lambda r, k: r[f"mean_iso_accel_zero_{k}"] + r[f"mean_iso_accel_max_speed_{k}"]
    assert gain(report, "after") >= gain(report, "before")
    assert json_sum_peak(better) <= budget * (1 + 1e-9)
    with pytest.raises(ValueError, match=r"^objective"):
        opspace.optimize(arm, objective="nope")


def json_sum_peak(arm):
    d = json.loads(arm.to_json())
    parts = d["links"] if "links" in d else d["joints"]
    return sum(p["actuator"]["peak_torque"] for p in parts)


@pytest.mark.parametrize("name", ["khatib-burdick-1986-initial", "ur5"])
def test_a_sweep_optimizes_at_each_budget_within_it(name):
    arm = opspace.preset(name)
    own = json_sum_peak(arm)
    points = opspace.sweep(arm, 0.8 * own, 1.2 * own, 3, max_iterations=20, restarts=0)
    assert [round(b / own, 6) for b, _, _ in points] == [0.8, 1.0, 1.2]
    for budget, better, report in points:
        assert json_sum_peak(better) <= budget * (1 + 1e-9)
        assert report["sum_peak_torque_after"] == pytest.approx(json_sum_peak(better))
    with pytest.raises(ValueError, match=r"^low, high, count: 10 to 5 N·m: need 0 < low < high"):
        opspace.sweep(arm, 10.0, 5.0, 3)


def small_catalogue(tmp_path):
    """Two motors and two gear families of the built-in catalogue, for a quick study."""
    full = json.loads((ROOT / "assets" / "actuators" / "catalogue.json").read_text())
    keep = lambda entries, names: [e for e in entries if e["name"] in names]
    small = {
        "motors": keep(full["motors"], {"maxon EC 60 flat 100 W", "maxon EC 90 flat 160 W"}),
        "gears": keep(full["gears"], {"Harmonic Drive CSG-25-2A", "Harmonic Drive CSG-32-2A"}),
    }
    path = tmp_path / "catalogue.json"
    path.write_text(json.dumps(small))
    return path


@pytest.mark.parametrize("name", ["khatib-burdick-1986-initial", "ur5"])
def test_choose_drives_picks_catalogue_drives_within_the_mass_budget(name, tmp_path):
    arm = opspace.preset(name)
    cat = small_catalogue(tmp_path)
    driven, report = opspace.choose_drives(arm, 12.0, catalogue=cat, max_rounds=1)
    assert report["drive_mass"] <= 12.0
    assert len(report["drives"]) == arm.dof
    d = json.loads(driven.to_json())
    parts = d["links"] if "links" in d else d["joints"]
    for part, chosen in zip(parts, report["drives"]):
        assert part["actuator"]["motor"]["name"] == chosen["motor"]
        assert part["actuator"]["gear"]["ratio"] == chosen["ratio"]
        assert chosen["top_speed"] > part["actuator"]["max_speed"]
    # The arm it returns is analysed with its drives: r0 where the report's design is.
    assert driven.summary()["mean_iso_accel_zero"] > 0.0
    with pytest.raises(ValueError, match=r"^mass_budget: infeasible: 0\.1 kg"):
        opspace.choose_drives(arm, 0.1, catalogue=cat)
    with pytest.raises(ValueError, match=r"^placement"):
        opspace.choose_drives(arm, 12.0, catalogue=cat, placement="beside")
