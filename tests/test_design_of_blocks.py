"""design_of reads the design of the 1-DOF loops built from Drake's blocks (primitives=True)."""

import math

import numpy as np
import pytest

from drake_manip.analysis import design_check, design_of
from drake_manip.loops import build_one_dof_loop


@pytest.mark.parametrize("mass, omega, zeta", [(2.0, 4.0, 0.5), (0.5, 10.0, 1.0)])
def test_pd_gain_block_gives_the_design_on_the_mass(mass, omega, zeta):
    # k_p = m omega^2, k_v = 2 m zeta omega (7.25, 7.26), read back on the plant's mass.
    loop = build_one_dof_loop(controller="pd", plant_params=dict(mass=mass), omega=omega, zeta=zeta,
                              primitives=True)
    for target in (loop, loop.diagram):
        design = design_of(target)
        assert design.omega == pytest.approx((omega,), rel=1e-12)
        assert design.zeta == pytest.approx((zeta,), rel=1e-12)
        assert design.ki == (0.0,)
        assert design.source == "PD controller"


def test_physical_gains_on_another_mass():
    # k_p = 18, k_v = 6 on m = 2: omega = sqrt(9) = 3, zeta = 6 / (2 sqrt(18 * 2)) = 0.5.
    loop = build_one_dof_loop(controller="pd", plant_params=dict(mass=2.0), kp=18.0, kv=6.0,
                              primitives=True)
    design = design_of(loop)
    assert design.omega == pytest.approx((3.0,), rel=1e-12)
    assert design.zeta == pytest.approx((0.5,), rel=1e-12)


def test_servo_gain_block_is_unit_mass():
    # k'_p = omega^2, k'_v = 2 zeta omega (7.27, 7.28), whatever the mass.
    loop = build_one_dof_loop(controller="servo", plant_params=dict(mass=3.0), omega=6.0, zeta=0.7,
                              primitives=True)
    design = design_of(loop)
    assert design.omega == pytest.approx((6.0,), rel=1e-12)
    assert design.zeta == pytest.approx((0.7,), rel=1e-12)
    assert design.source == "servo"


def test_design_check_matches_the_block_loop_poles():
    loop = build_one_dof_loop(controller="pd", plant_params=dict(mass=2.0), omega=4.0, zeta=0.5,
                              desired=1.0, primitives=True)
    check = design_check(loop)
    expected = [complex(-2.0, s * 4.0 * math.sqrt(0.75)) for s in (1, -1)]
    assert np.allclose(sorted(check.design.poles, key=lambda p: p.imag), sorted(expected, key=lambda p: p.imag))
    assert check.max_error < 1e-9


def test_spring_only_block_has_zero_damping():
    # k_p = m omega^2 = 32 on m = 2, k_v = 0: omega 4, zeta 0 (7.16).
    loop = build_one_dof_loop(controller="pd", plant_params=dict(mass=2.0), kp=32.0, kv=0.0,
                              primitives=True)
    design = design_of(loop)
    assert design.omega == pytest.approx((4.0,), rel=1e-12)
    assert design.zeta == (0.0,)


def test_a_passive_loop_has_no_design():
    assert design_of(build_one_dof_loop(controller=None)) is None
