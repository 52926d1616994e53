"""The CLI's JSON checked in Python against closed forms derived independently of the Rust code.

Deep water, regular wave of amplitude A and frequency ω (linear theory):
  energy flux per metre of crest  J = ρ g² A² / (4 ω)          (½ρgA² times c_g = g / 2ω)
  an axisymmetric heaving body absorbs at most  P_max = J λ / 2π = ρ g³ A² / (4 ω³)
which the reactive optimum (3.34–3.35) must reach.
"""
import math

import numpy as np
import pytest

RHO, G = 1025.0, 9.81


@pytest.mark.parametrize("period", [6.0, 9.0, 12.0])
def test_reactive_optimum_reaches_axisymmetric_bound(wec_json, period):
    r = wec_json("freq", "--radius", "5", "--period", str(period), "--amplitude", "1",
                 "--optimize", "damping,stiffness")
    omega = 2 * math.pi / period
    j = RHO * G**2 / (4 * omega)
    p_max = RHO * G**3 / (4 * omega**3)
    assert r["wave_power_per_metre"] == pytest.approx(j, rel=1e-9)
    assert r["power"] == pytest.approx(p_max, rel=1e-9)
    assert r["capture_width"] == pytest.approx(G / omega**2, rel=1e-9)


def test_power_is_quadratic_in_amplitude(wec_json):
    """Linearity: with fixed C and K the absorbed power scales with A² exactly."""
    p = [wec_json("freq", "--radius", "5", "--period", "8", "--amplitude", str(a),
                  "--damping-star", "1")["power"] for a in (0.5, 1.0, 2.0)]
    np.testing.assert_allclose(np.array(p) / p[1], [0.25, 1.0, 4.0], rtol=1e-12)
