"""Facts about honest plots: envelopes, own axes, aligned zeros, slow motion, failure cue."""

from __future__ import annotations

import numpy as np
import pytest
from playwright.sync_api import expect

from cartpole_ftc import simulate

from .support import chart, node, outcome, present, skip_to_end, time_slider_to_end, until


def test_u_is_an_envelope_d_and_g_hat_have_their_own_axes_and_zeros_align(tab_at):
    tab = tab_at("/?preset=scenario-2")
    page = tab.page
    page.get_by_role("button", name="Run").click()
    skip_to_end(page)
    u = chart(page, "Control force u")
    assert u["labels"][1:3] == ["u max (N)", "u min (N)"]  # then the limit's band, if any
    widest = max(
        hi - lo
        for hi, lo in zip(u["data"][1], u["data"][2], strict=True)
        if present(hi) and present(lo)
    )
    assert widest > 10  # the period-2 chattering is a band, not an aliased line
    d = chart(page, "Disturbance and kicks")
    assert d["labels"][1:] == ["d (N)"]
    assert d["scales"]["N"]["max"] < 5  # 1 N is not drawn on an axis scaled for 130 N
    g = chart(page, "Adaptive gain")
    assert g["labels"][1:] == ["Ĝ (N)", "ΔĜ (mN)"]
    span = g["scales"]["mN"]["max"] - g["scales"]["mN"]["min"]
    rise = max(v for v in g["data"][2] if present(v))
    played = simulate({"preset": "scenario-2"})
    g_hat, t = np.array(played.trajectory.g_hat), np.array(played.trajectory.t)
    settled = g_hat[np.searchsorted(t, played.metrics.settling_time)]
    assert rise == pytest.approx((g_hat[-1] - settled) * 1e3, rel=1e-4)  # in mN
    assert rise < 0.1 and rise > span / 2  # Ĝ moves by 5e-5 N and fills its own axis
    xt = chart(page, "Cart position x")
    for key in ("m", "rad"):
        assert xt["scales"][key]["min"] == -xt["scales"][key]["max"]
    assert tab.errors == []


def test_a_run_that_diverges_within_a_second_plays_slowly_ends_with_its_reason_and_a_red_marker(
    tab_at,
):
    tab = tab_at("/?preset=paper-gains")
    page = tab.page
    page.get_by_role("button", name="Run").click()
    expect(page.locator("p").filter(has_text="slow motion")).to_be_visible(timeout=2000)
    time_slider_to_end(page)  # its 4 s of slow motion are seen to start: no need to watch
    line = outcome(page)
    assert line.startswith("Outcome: diverged at t = 0.031 s")
    assert "normal form's domain" in line  # the reason, said plainly
    until(lambda: node(page, "/track/failure")["visible"] is True)
    assert node(page, "/track/failure")["visible"] is True
    label = node(page, "/track/failure/label")
    assert "diverged at t = 0.031 s" in str(label["props"])
    rod = node(page, "/track/cart/pole/rod")
    assert tuple(rod["props"]["color"]) == (230, 20, 20)
    assert tab.errors == []
