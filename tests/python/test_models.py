# The module's models against `remora dynamics` (the C++ command line) for the same states;
# the batch axis against a loop; params; bad input raises ValueError.
import json

import numpy as np
import pytest

import remora
from conftest import run_cli


def states(n, m, seed=7):
    rng = np.random.default_rng(seed)
    q = rng.uniform(-1, 1, (n, 6))
    q[:, 3:] *= 1.2  # angles within (-1.2, 1.2) rad: theta away from ±pi/2
    return q, rng.uniform(-1, 1, (n, 6)), rng.uniform(-0.3, 0.3, (n, 3)), rng.uniform(-5, 5, (n, m))


@pytest.mark.parametrize("name", sorted(remora.models))
def test_dynamics_equal_the_cli(name, remora_exe):
    model = remora.models[name]
    q, qdot, vc, tau = states(8, model.num_thrusters)
    lines = "".join(json.dumps({"q": q[k].tolist(), "qdot": qdot[k].tolist(),
                                "vc": vc[k].tolist(), "tau": tau[k].tolist()}) + "\n"
                    for k in range(len(q)))
    done = run_cli(remora_exe, "dynamics", "--model", name, stdin=lines)
    assert done.returncode == 0, done.stderr
    out = [json.loads(line) for line in done.stdout.splitlines()]
    assert len(out) == len(q)
    M, H, S = model.dynamics(q, qdot, vc)
    qddot = model.forward_dynamics(q, qdot, vc, tau)
    for k, line in enumerate(out):
        # The same compiled functions on the same doubles (JSON keeps them exactly).
        np.testing.assert_array_equal(M[k], np.array(line["M"]))
        np.testing.assert_array_equal(H[k], np.array(line["H"]))
        np.testing.assert_array_equal(S[k], np.array(line["S"]))
        np.testing.assert_array_equal(qddot[k], np.array(line["qddot"]))


@pytest.mark.parametrize("name", sorted(remora.models))
def test_batch_equals_a_loop(name):
    model = remora.models[name]
    q, qdot, vc, tau = states(50, model.num_thrusters, seed=3)
    M, H, S = model.dynamics(q, qdot, vc)
    qddot = model.forward_dynamics(q, qdot, vc, tau)
    assert M.shape == (50, 6, 6) and H.shape == (50, 6) and S.shape == (50, 6, model.num_thrusters)
    assert qddot.shape == (50, 6)
    for k in range(len(q)):
        Mk, Hk, Sk = model.dynamics(q[k], qdot[k], vc[k])
        assert Mk.shape == (6, 6)
        np.testing.assert_array_equal(M[k], Mk)
        np.testing.assert_array_equal(H[k], Hk)
        np.testing.assert_array_equal(S[k], Sk)
        np.testing.assert_array_equal(qddot[k],
                                      model.forward_dynamics(q[k], qdot[k], vc[k], tau[k]))
    # M qddot + H = S tau, and a single current broadcast over the batch.
    for k in range(len(q)):
        np.testing.assert_allclose(M[k] @ qddot[k] + H[k], S[k] @ tau[k], atol=1e-9)
    M1, H1, _ = model.dynamics(q, qdot, vc[0])
    np.testing.assert_array_equal(H1[5], model.dynamics(q[5], qdot[5], vc[0])[1])


def test_params_names_units_and_values():
    auv = remora.models["micro_auv"]
    p = auv.params()
    assert len(p) == 64 and list(p)[:4] == ["m", "J_xx", "J_yy", "J_zz"]
    assert p["m"] == 2.5 and p.units["m"] == "kg" and p.units["J_xx"] == "kg m^2"
    assert auv.thruster_names == ("s1", "s2", "s3", "d1", "d2", "d3")
    assert {c["name"] for c in auv.function_costs} >= {"dynamics", "forward_dynamics"}
    q, qdot = np.zeros(6), np.zeros(6)
    q[3] = 0.2
    heavier = p.copy()
    heavier["m"] = 3.0
    assert auv.params()["m"] == 2.5  # a fresh copy each time
    M_default = auv.dynamics(q, qdot)[0]
    M_heavy = auv.dynamics(q, qdot, params=heavier)[0]
    np.testing.assert_allclose(M_heavy[0, 0] - M_default[0, 0], 0.5)
    np.testing.assert_array_equal(auv.dynamics(q, qdot, params={"m": 3.0})[0], M_heavy)
    with pytest.raises(KeyError, match="micro_auv"):
        remora.models["submarine"]
    with pytest.raises(ValueError, match="params"):
        p["m"] = float("inf")


BAD = [
    ("q", lambda m: m.dynamics([1, 2, 3], np.zeros(6))),
    ("q", lambda m: m.dynamics(np.zeros((2, 3, 6)), np.zeros(6))),
    ("qdot", lambda m: m.dynamics(np.zeros(6), [0, 0, 0, 0, 0, np.nan])),
    ("q", lambda m: m.dynamics([0, 0, 0, 0, np.inf, 0], np.zeros(6))),
    ("q", lambda m: m.dynamics(["a"] * 6, np.zeros(6))),
    ("q", lambda m: m.dynamics(np.zeros(6, dtype=complex), np.zeros(6))),
    ("q", lambda m: m.dynamics([[0] * 6, [0] * 5], np.zeros(6))),
    ("q", lambda m: m.dynamics(None, np.zeros(6))),
    ("vc", lambda m: m.dynamics(np.zeros(6), np.zeros(6), vc=[0, 0])),
    ("batch", lambda m: m.dynamics(np.zeros((3, 6)), np.zeros((4, 6)))),
    ("tau", lambda m: m.forward_dynamics(np.zeros(6), np.zeros(6), None, [1, 2])),
    ("tau", lambda m: m.forward_dynamics(np.zeros(6), np.zeros(6))),
    ("theta", lambda m: m.forward_dynamics([0, 0, 0, 0, np.pi / 2, 0], np.zeros(6), None,
                                           np.zeros(6))),
    ("params", lambda m: m.dynamics(np.zeros(6), np.zeros(6), params={"nope": 1.0})),
    ("params", lambda m: m.dynamics(np.zeros(6), np.zeros(6), params={"m": float("nan")})),
    ("params", lambda m: m.dynamics(np.zeros(6), np.zeros(6), params={"m": "heavy"})),
    ("params", lambda m: m.dynamics(np.zeros(6), np.zeros(6), params=[1, 2, 3])),
]


@pytest.mark.parametrize("field,call", BAD, ids=[f"{i}-{f}" for i, (f, _) in enumerate(BAD)])
def test_bad_input_raises_value_error_naming_the_field(field, call):
    with pytest.raises(ValueError, match=field):
        call(remora.models["micro_auv"])


def test_empty_batch_and_the_core_checks_shapes_too():
    auv = remora.models["micro_auv"]
    M, H, S = auv.dynamics(np.zeros((0, 6)), np.zeros((0, 6)))
    assert M.shape == (0, 6, 6)
    core = remora._remora.models["micro_auv"]  # the compiled function, past the Python checks
    with pytest.raises(ValueError):
        core["dynamics"](np.zeros(64), np.zeros((2, 6)), np.zeros((3, 6)), np.zeros((2, 3)))
    with pytest.raises(ValueError):
        core["dynamics"](np.zeros(3), np.zeros((2, 6)), np.zeros((2, 6)), np.zeros((2, 3)))
    with pytest.raises((ValueError, TypeError)):
        core["dynamics"](np.zeros(64), "not an array", np.zeros((2, 6)), np.zeros((2, 3)))


def test_a_state_too_large_for_the_model_is_refused_as_the_cli_refuses_it(remora_exe):
    """qdot = 1e200 is finite, but H squares it to infinity: `remora dynamics` answers such a
    line with an error, and so does Python, naming the result (and the row of a batch)."""
    auv = remora.models["micro_auv"]
    huge = np.full(6, 1e200)
    with pytest.raises(ValueError, match="the result H is not finite") as single:
        auv.dynamics(np.zeros(6), huge)
    line = json.dumps({"q": [0] * 6, "qdot": [1e200] * 6, "tau": [0] * 6})
    r = run_cli(remora_exe, "dynamics", stdin=line + "\n")
    assert str(single.value) in json.loads(r.stdout)["error"]
    states_ = np.zeros((3, 6))
    states_[2] = huge
    with pytest.raises(ValueError, match="row 2: the result H is not finite"):
        auv.dynamics(np.zeros((3, 6)), states_)
    with pytest.raises(ValueError, match="row 2: the result qddot is not finite"):
        auv.forward_dynamics(np.zeros((3, 6)), states_, None, np.zeros(6))


@pytest.mark.parametrize("name,value,message", [
    ("m", 0.0, "must be > 0, got 0"),
    ("J_zz", -1e-3, "must be > 0"),
    ("rho", 0.0, "must be > 0"),
    ("volume", -1.0, "must be > 0"),
    ("m_ay", -0.5, "must be >= 0"),
    ("N_rr", -2.0, "must be >= 0"),
])
def test_physically_impossible_params_are_refused(name, value, message):
    """The vehicle file's bounds, applied to a Params: by item assignment, in a dict of values,
    and by the compiled core past the Python checks. Values the file allows stay allowed."""
    auv = remora.models["micro_auv"]
    p = auv.params()
    with pytest.raises(ValueError, match=rf"params\['{name}'\]: {message}"):
        p[name] = value
    with pytest.raises(ValueError, match=rf"params\['{name}'\]: {message}"):
        auv.dynamics(np.zeros(6), np.zeros(6), params={name: value})
    array = auv.params().to_array()
    array[list(p).index(name)] = value
    core = remora._remora.models["micro_auv"]
    with pytest.raises(ValueError, match=message):
        core["dynamics"](array, np.zeros((1, 6)), np.zeros((1, 6)), np.zeros((1, 3)))
    p["N_r"] = 0.0  # zero damping is allowed, as in the file
    p["r_B_z"] = -0.01  # any sign
    assert np.isfinite(auv.dynamics(np.zeros(6), np.ones(6), params=p)[1]).all()


def test_a_thruster_without_a_direction_is_refused():
    auv = remora.models["micro_auv"]
    with pytest.raises(ValueError, match="thruster s2's direction"):
        auv.dynamics(np.zeros(6), np.zeros(6), params={"s2_d_x": 0, "s2_d_y": 0, "s2_d_z": 0})
