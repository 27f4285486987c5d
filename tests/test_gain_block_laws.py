"""The control picture of a 1-DOF loop built from Drake's blocks states the chapter's laws and signals."""

import html

import numpy as np
from pydrake.systems.primitives import MatrixGain

from drake_manip.loops import build_one_dof_loop
from drake_manip.output.block_laws import law_of, signal_name
from drake_manip.output.control_picture import control_diagram


def test_pd_gain_block_is_drawn_with_its_law_and_makes_f():
    loop = build_one_dof_loop(controller="pd", omega=4.0, zeta=0.5, primitives=True)
    pd = loop.system("PD controller")
    assert law_of(pd) == "f = -k_p (x - x_d) - k_v x'  (7.20)"
    assert signal_name(pd.get_output_port()) == "f"
    picture = control_diagram(loop.diagram)
    assert "(7.20)" in html.unescape(picture.get_node("PD controller").attr["label"])


def test_servo_and_model_based_portion_blocks():
    loop = build_one_dof_loop(controller="servo", omega=4.0, primitives=True)
    servo, portion = loop.system("servo"), loop.system("model-based portion")
    assert law_of(servo) == "f' = x''_d - k'_v e' - k'_p e  (7.35)"
    assert signal_name(servo.get_output_port()) == "f'"
    assert law_of(portion) == "f = m^ f' + b^(x, x')  (7.30)"


def test_a_gain_of_another_name_has_no_law():
    gain = MatrixGain(np.eye(2))
    gain.set_name("scale")
    assert law_of(gain) is None
