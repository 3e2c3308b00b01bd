#!/usr/bin/env python3
"""Reference values from Pinocchio for the spatial core: a test-time oracle only.

Reads the committed URDFs (assets/robots/panda/panda.urdf, assets/robots/ur5/ur5_robot.urdf),
builds Pinocchio models with the Panda's finger joints locked at 0, and writes, for random
configurations and joint rates, M, g, b, J, J̇q̇ (classical), and for the position and pose
tasks Λ, E, γ0, γv and both radii to crates/opspace/tests/fixtures/pinocchio-<robot>.json.

The operational-space quantities past Pinocchio's blocks are computed here independently
of the Rust code: b̃'s quadratic form from n(n+1)/2 Pinocchio RNEA calls, the radii by
enumerating every facet of the zonotope with numpy's SVD null vectors.

Run (pinned versions in scripts/pinocchio-requirements.txt):
    python3 -m venv /tmp/pin && /tmp/pin/bin/pip install -r scripts/pinocchio-requirements.txt
    /tmp/pin/bin/python scripts/pinocchio-fixtures.py
"""

import itertools
import json
import os

import numpy as np
import pinocchio as pin

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

ROBOTS = [
    # name, URDF, tool frame, joints to lock at 0
    ("panda", "assets/robots/panda/panda.urdf", "panda_hand_tcp", ["panda_finger_joint1", "panda_finger_joint2"]),
    ("ur5", "assets/robots/ur5/ur5_robot.urdf", "ee_link", []),
]

TASKS = {"position": [0, 1, 2], "pose": [0, 1, 2, 3, 4, 5]}
SAMPLES = 12
TINY = 1e-12


def inscribed_radius(m):
    """min over facet normals u of sum_i |u . m_i|: u spans the null space of each
    (rows-1)-subset of the generators that has rank rows-1."""
    rows, n = m.shape
    if np.linalg.matrix_rank(m) < rows:
        return 0.0
    best = np.inf
    for subset in itertools.combinations(range(n), rows - 1):
        sub = m[:, subset]
        if rows == 1:
            u = np.array([1.0])
        else:
            _, s, vt = np.linalg.svd(sub.T)
            if s[-1] <= 1e-9 * s[0]:
                continue
            u = vt[-1]
        best = min(best, np.abs(u @ m).sum())
    return float(best)


def gamma_zero(peak, g):
    return [max(0.0, min(p - gi, p + gi)) for p, gi in zip(peak, g)]


def gamma_max_speed(peak_v, speed, g, b_pairs, b_squares):
    n = len(peak_v)
    out = []
    for i in range(n):
        centrifugal = sum(b_squares[i, k] * speed[k] ** 2 for k in range(n))
        nu = sum(abs(b_pairs[(j, k)][i]) * speed[j] * speed[k] for j in range(n) for k in range(j + 1, n))
        load = g[i] + centrifugal
        lo, hi = -peak_v[i] - load + nu, peak_v[i] - load - nu
        out.append(min(-lo, hi) if lo < 0.0 < hi else 0.0)
    return out


def reduced_model(urdf, locked):
    """The model of the committed `urdf` with the joints `locked` fixed at 0."""
    full = pin.buildModelFromUrdf(os.path.join(ROOT, urdf))
    lock_ids = [full.getJointId(j) for j in locked]
    return pin.buildReducedModel(full, lock_ids, pin.neutral(full)) if lock_ids else full


def blocks(model, data, fid, q, qd):
    """Pinocchio's blocks at q, q̇: M (symmetrised), g, b = C(q, q̇)q̇ and the frame's J
    (LOCAL_WORLD_ALIGNED)."""
    zero = np.zeros(model.nv)
    m = pin.crba(model, data, q)
    m = np.triu(m) + np.triu(m, 1).T
    g = pin.computeGeneralizedGravity(model, data, q).copy()
    b = pin.rnea(model, data, q, qd, zero) - g
    j = pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED).copy()
    return m, g, b, j


def samples_of(model, data, fid, rng, count):
    """Every block at `count` random configurations and rates of `model`, the tool at frame `fid`."""
    n = model.nv
    lower, upper = model.lowerPositionLimit, model.upperPositionLimit
    peak = model.effortLimit.tolist()
    speed = model.velocityLimit.tolist()
    samples = []
    for _ in range(count):
        q = lower + (upper - lower) * rng.random(n)
        qd = (rng.random(n) * 2.0 - 1.0) * model.velocityLimit
        zero = np.zeros(n)
        m, g, b, j = blocks(model, data, fid, q, qd)
        pin.forwardKinematics(model, data, q, qd, zero)
        pin.updateFramePlacements(model, data)
        acc = pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
        h = np.concatenate([acc.linear, acc.angular])
        tool_pos = data.oMf[fid].translation.copy()
        m_inv = np.linalg.inv(m)

        def coefficients(qdot):
            pin.forwardKinematics(model, data, q, qdot, zero)
            pin.updateFramePlacements(model, data)
            a = pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
            return pin.rnea(model, data, q, qdot, zero) - g, np.concatenate([a.linear, a.angular])

        unit = np.eye(n)
        b_sq, h_sq = zip(*(coefficients(unit[i]) for i in range(n)))
        b_sq, h_sq = np.array(b_sq).T, np.array(h_sq).T
        b_pair, h_pair = {}, {}
        for a_, c_ in itertools.combinations(range(n), 2):
            bb, hh = coefficients(unit[a_] + unit[c_])
            b_pair[(a_, c_)] = bb - b_sq[:, a_] - b_sq[:, c_]
            h_pair[(a_, c_)] = hh - h_sq[:, a_] - h_sq[:, c_]
        tasks = {}
        for task, rows in TASKS.items():
            jt = j[rows, :]
            e = jt @ m_inv
            lam = np.linalg.inv(e @ jt.T)
            jl = jt.T @ lam
            c_tilde = b_sq - jl @ h_sq[rows, :]
            b_tilde = {k: b_pair[k] - jl @ h_pair[k][rows] for k in b_pair}
            g0 = gamma_zero(peak, g)
            gv = gamma_max_speed(peak, speed, g, b_tilde, c_tilde)
            tasks[task] = {
                "lambda": lam.tolist(),
                "e": e.tolist(),
                "gamma_zero": g0,
                "gamma_max_speed": gv,
                "iso_accel_zero": inscribed_radius(e * np.array(g0)),
                "iso_accel_max_speed": inscribed_radius(e * np.array(gv)),
            }
        samples.append({
            "q": q.tolist(),
            "qd": qd.tolist(),
            "tool_in_base": tool_pos.tolist(),
            "mass_matrix": m.tolist(),
            "gravity_torque": g.tolist(),
            "coriolis_torque": b.tolist(),
            "jacobian": j.tolist(),
            "jdot_qdot": h.tolist(),
            "tasks": tasks,
        })
    return samples


def header(urdf, tool, locked):
    """What every URDF fixture says first: its generator, Pinocchio's version, the robot."""
    return {
        "generator": "scripts/pinocchio-fixtures.py",
        "pinocchio": pin.__version__,
        "urdf": urdf,
        "tool_frame": tool,
        "locked": locked,
    }


def write_fixture(name, out):
    """Writes `out` as crates/opspace/tests/fixtures/NAME; returns the path."""
    path = os.path.join(ROOT, "crates", "opspace", "tests", "fixtures", name)
    with open(path, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    return path


def main():
    rng = np.random.default_rng(20261214)
    for name, urdf, tool, locked in ROBOTS:
        model = reduced_model(urdf, locked)
        data = model.createData()
        fid = model.getFrameId(tool)
        n = model.nv
        samples = samples_of(model, data, fid, rng, SAMPLES)
        out = {
            **header(urdf, tool, locked),
            "angular_weight": 1.0,
            "samples": samples,
        }
        path = write_fixture(f"pinocchio-{name}.json", out)
        print(f"{path}: {len(samples)} samples, n = {n}")
        payload_cases(name, urdf, tool, locked)
    planar_payload_cases()
    drive_cases()


# A motor and a gear on every joint of the Panda (crates/opspace/tests/pinocchio.rs builds
# the same drives): the rotor turns N times the joint, so Pinocchio's model.armature holds
# N² (J_rotor + J_gear); the drive's mass is a point mass at the joint on the parent link
# (appended to the parent joint at the joint's placement), or, for the joints listed in
# DRIVE_AFTER, on the link the joint moves. The gear caps the torque at the URDF's effort
# (the motor's line stays above it up to the URDF's velocity), so the limits are the
# URDF's and only the dynamics change.
DRIVE_RATIO = 100.0
DRIVE_AFTER = [3]


def drive_of(i):
    return {
        "rotor_inertia": 2e-5 + 1e-6 * i,
        "gear_inertia": 5e-6,
        "mass": 0.5 + 0.1 * i,
        "gear_mass": 0.2,
        "placement": "after" if i in DRIVE_AFTER else "before",
    }


def drive_cases():
    name, urdf, tool, locked = ROBOTS[0]
    model = reduced_model(urdf, locked)
    drives = [drive_of(i) for i in range(model.nv)]
    armature = np.zeros(model.nv)
    for i, d in enumerate(drives):
        joint = i + 1
        armature[i] = DRIVE_RATIO**2 * (d["rotor_inertia"] + d["gear_inertia"])
        body = pin.Inertia(d["mass"] + d["gear_mass"], np.zeros(3), np.zeros((3, 3)))
        if d["placement"] == "after":
            model.appendBodyToJoint(joint, body, pin.SE3.Identity())
        else:
            model.appendBodyToJoint(model.parents[joint], body, model.jointPlacements[joint])
    model.armature = armature
    data = model.createData()
    fid = model.getFrameId(tool)
    rng = np.random.default_rng(20261221)
    out = {
        **header(urdf, tool, locked),
        "ratio": DRIVE_RATIO,
        "drives": drives,
        "armature": armature.tolist(),
        "samples": samples_of(model, data, fid, rng, 6),
    }
    path = write_fixture(f"pinocchio-{name}-drives.json", out)
    print(f"{path}: {len(out['samples'])} samples with drives")


# The tool centre point moved from the tool frame (xyz, rpy) and what it holds: its centre
# of mass in the TCP frame and its inertia about it, per kg of payload.
TCP = {"xyz": [0.03, -0.02, 0.10], "rpy": [0.2, -0.1, 0.3]}
PAYLOAD_COM = [0.01, 0.02, 0.04]
PAYLOAD_INERTIA_PER_KG = {"ixx": 0.002, "ixy": 0.0002, "ixz": -0.0001, "iyy": 0.003, "iyz": 0.00015, "izz": 0.004}
PAYLOAD_MASSES = [0.0, 1.0, 5.0]
PAYLOAD_SAMPLES = 4


def payload_cases(name, urdf, tool, locked):
    """The same blocks with the tool point at TCP and a payload appended there as a fixed
    body (Model.appendBodyToJoint), for each of PAYLOAD_MASSES; the zero case has no body
    at all (a massless payload adds nothing)."""
    rng = np.random.default_rng(20261218)
    cases = []
    for mass in PAYLOAD_MASSES:
        model = reduced_model(urdf, locked)
        frame = model.frames[model.getFrameId(tool)]
        tcp = pin.SE3(pin.rpy.rpyToMatrix(*TCP["rpy"]), np.array(TCP["xyz"]))
        placement = frame.placement * tcp
        inertia = {k: v * mass for k, v in PAYLOAD_INERTIA_PER_KG.items()}
        if mass > 0.0:
            i = inertia
            tensor = np.array([
                [i["ixx"], i["ixy"], i["ixz"]],
                [i["ixy"], i["iyy"], i["iyz"]],
                [i["ixz"], i["iyz"], i["izz"]],
            ])
            model.appendBodyToJoint(frame.parentJoint, pin.Inertia(mass, np.array(PAYLOAD_COM), tensor), placement)
        fid = model.addFrame(pin.Frame("opspace_tcp", frame.parentJoint, placement, pin.FrameType.OP_FRAME))
        data = model.createData()
        cases.append({
            "tcp": TCP,
            "payload": {"mass": mass, "com": PAYLOAD_COM, "inertia": inertia},
            "samples": samples_of(model, data, fid, rng, PAYLOAD_SAMPLES),
        })
    out = {
        **header(urdf, tool, locked),
        "cases": cases,
    }
    path = write_fixture(f"pinocchio-{name}-payload.json", out)
    print(f"{path}: {len(cases)} cases of {PAYLOAD_SAMPLES} samples")


# The paper's Fig. 5 design (crates/opspace/src/model/planar.rs, `khatib-burdick-1986-initial`):
# length, mass, centre of mass along the link, inertia about it, peak torque, torque at max
# speed; max speed 2 rad/s; gravity 9.81 along -y.
FIG5 = [(0.5, 12.5, 0.25, 1.602, 500.0, 350.0), (0.5, 9.5, 0.25, 0.664, 200.0, 140.0)]
PLANAR_PAYLOAD_COM = [0.05, 0.02]
PLANAR_PAYLOAD_IZZ_PER_KG = 0.01


# A planar tool point off the end of the last link: (x, y) in the link's frame and a turn
# about z (the design file's "tool": {"xyz": [x, y, 0], "rpy": [0, 0, turn]}).
PLANAR_TOOL = (0.1, -0.05, 0.4)
PLANAR_TOOL_MASS = 3.0


def planar_payload_cases():
    """The Fig. 5 arm built in Pinocchio (revolute z joints, laminas), with 0, 1 and 5 kg
    appended at the tool point plus PLANAR_PAYLOAD_COM, and PLANAR_TOOL_MASS at the offset
    tool point PLANAR_TOOL (its centre of mass in the tool's frame): M, g, b, J's x and y
    rows, and the (x, y) task's gamma and radii."""
    rng = np.random.default_rng(20261219)
    cases = []
    for mass, offset in [(m, None) for m in PAYLOAD_MASSES] + [(PLANAR_TOOL_MASS, PLANAR_TOOL)]:
        model = pin.Model()
        model.gravity.linear = np.array([0.0, -9.81, 0.0])
        parent, at = 0, 0.0
        for k, (length, m, rx, inertia, peak, at_speed) in enumerate(FIG5):
            jid = model.addJoint(parent, pin.JointModelRZ(), pin.SE3(np.eye(3), np.array([at, 0.0, 0.0])), f"joint{k + 1}",
                                 np.array([peak]), np.array([2.0]), np.array([-np.pi]), np.array([np.pi]))
            model.appendBodyToJoint(jid, pin.Inertia(m, np.array([rx, 0.0, 0.0]), np.diag([inertia / 2, inertia / 2, inertia])), pin.SE3.Identity())
            parent, at = jid, length
        if offset is None:
            tool = pin.SE3(np.eye(3), np.array([at, 0.0, 0.0]))
        else:
            dx, dy, turn = offset
            tool = pin.SE3(pin.utils.rotate("z", turn), np.array([at + dx, dy, 0.0]))
        if mass > 0.0:
            com = np.array([PLANAR_PAYLOAD_COM[0], PLANAR_PAYLOAD_COM[1], 0.0])
            izz = PLANAR_PAYLOAD_IZZ_PER_KG * mass
            model.appendBodyToJoint(parent, pin.Inertia(mass, com, np.diag([0.0, 0.0, izz])), tool)
        fid = model.addFrame(pin.Frame("tool", parent, tool, pin.FrameType.OP_FRAME))
        data = model.createData()
        n = model.nv
        samples = []
        for _ in range(PAYLOAD_SAMPLES):
            q = -np.pi + 2 * np.pi * rng.random(n)
            qd = (rng.random(n) * 2.0 - 1.0) * 2.0
            mm, g, b, j = blocks(model, data, fid, q, qd)
            e = j[[0, 1], :] @ np.linalg.inv(mm)
            peak = [l[4] for l in FIG5]
            g0 = gamma_zero(peak, g)
            samples.append({
                "q": q.tolist(),
                "qd": qd.tolist(),
                "mass_matrix": mm.tolist(),
                "gravity_torque": g.tolist(),
                "coriolis_torque": b.tolist(),
                "jacobian_xy": j[[0, 1], :].tolist(),
                "gamma_zero": g0,
                "iso_accel_zero": inscribed_radius(e * np.array(g0)),
            })
        case = {
            "payload": {"mass": mass, "com": PLANAR_PAYLOAD_COM + [0.0],
                        "inertia": {"ixx": 0.0, "iyy": 0.0, "izz": PLANAR_PAYLOAD_IZZ_PER_KG * mass}},
            "samples": samples,
        }
        if offset is not None:
            case["tool"] = {"xyz": [offset[0], offset[1], 0.0], "rpy": [0.0, 0.0, offset[2]]}
        cases.append(case)
    path = write_fixture("pinocchio-planar-payload.json", {
        "generator": "scripts/pinocchio-fixtures.py", "pinocchio": pin.__version__,
        "design": "preset khatib-burdick-1986-initial", "cases": cases})
    print(f"{path}: {len(cases)} cases of {PAYLOAD_SAMPLES} samples")


if __name__ == "__main__":
    main()
