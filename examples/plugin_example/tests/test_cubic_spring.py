"""The example plugin's own tests use railmbs's contract suite."""

from railmbs_example_plugin import LinearCreep, LinearWear

import railmbs.testing as rt


def test_cubic_spring_contract():
    rt.check_force_element(
        "cubic_spring",
        {"k1_n_m": 100.0, "k3_n_m3": 1e4, "d_n_s_m": 2.0, "length0_m": 0.2},
        max_examples=10,
    )


def test_linear_wear_law_contract():
    rt.check_wear_law(LinearWear(k_kg_per_j=2e-9), max_examples=20)


def test_linear_creep_model_contract():
    rt.check_tangential_model(LinearCreep(), max_examples=20, rtol_linear=1e-9)
