"""The stepping controllers against other implementations: the fixed fuzzy controller against
FuzzySystem's evaluator, PID against its formula, AMLFC against the twin's own run of it."""

import numpy as np
import pytest

import amlfc


def test_fuzzy_is_the_default_system():
    f, sys = amlfc.Fuzzy(), amlfc.FuzzySystem.default()
    for e, de in [(0.0, 0.0), (1.3, -4.0), (-7.0, 30.0), (2.2, 2.2)]:
        assert f.step(e, de) == pytest.approx(sys.eval(e, de), abs=1e-12)
        assert f.telemetry["status"] == "ok"
    np.testing.assert_array_equal(f.sets["e_mean"], sys.e_mean)


def test_pid_is_its_formula():
    p = amlfc.Pid()
    kp, ki, kd = p.gains
    assert (kp, ki, kd) == (0.2, 0.1, 0.2)  # the paper's gains, section IV.B
    integral = 0.0
    for e, de in [(0.5, 1.0), (0.7, -2.0), (-0.2, 0.3)]:
        integral += e * p.dt_s
        assert p.step(e, de) == pytest.approx(kp * e + ki * integral + kd * de, abs=1e-15)
    assert amlfc.Pid({"kp": 0.5}).gains[0] == 0.5
    assert amlfc.PidTuned().gains != p.gains


def test_amlfc_adapts_within_its_invariants():
    a = amlfc.Amlfc()
    start = {k: v.copy() for k, v in a.sets.items()}
    for _ in range(400):
        a.step(2.0, 1.0)
    t = a.telemetry
    assert t["status"] == "ok" and t["p_e_deg"] == pytest.approx(2.0 + 0.1 * 1.0)  # eq. 9, tau_p = 0.1 s
    moved = a.sets
    assert not np.array_equal(moved["e_mean"], start["e_mean"])
    assert np.all(np.diff(moved["e_mean"]) > 0) and np.all(moved["e_width"] >= 1.5)
    a.reset()
    np.testing.assert_array_equal(a.sets["e_mean"], start["e_mean"])


def test_amlfc_in_a_loop_of_ones_own_replays_the_twin():
    # The twin's CSV holds the errors AMLFC got (10 digits) and what it answered: fed the same
    # errors, the stepping object gives the same U and the same adapted sets.
    r = amlfc.run("nonzero_initial", "amlfc")
    s = r.samples
    a = amlfc.Amlfc(scenario="nonzero_initial")
    u = np.array([a.step(e, de) for e, de in zip(s["e_deg"], s["de_dps"])])
    np.testing.assert_allclose(u, s["u"], atol=1e-6)
    np.testing.assert_allclose(a.sets["e_mean"], [s[f"e_mean_{k}_deg"][-1] for k in range(5)], atol=1e-6)


def test_afsmc_steps_in_volts():
    a = amlfc.Afsmc()
    u = a.step(1.0, 0.0, -1.0, 0.0)
    assert a.telemetry["status"] == "ok" and u == a.telemetry["u_v"] and abs(u) <= 24
