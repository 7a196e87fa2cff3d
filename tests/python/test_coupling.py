"""The calling orders a master may use within FMI 2.0's rules, and the loop
each gives with the sampled controller (docs/coupling.md):
fmpy drives the FMUs in each order, the scipy oracle computes each loop
independently, and our master's `--coupling` runs three of them."""

import numpy as np
import pytest

import loop
from conftest import our_master

NAME, KP, KI, KD = loop.TABLE4[3][:4]  # IGWO-PID


@pytest.fixture(scope="module")
def runs(plant_fmu, controller_fmu):
    """rotor_y of the IGWO row through fmpy, per order."""
    return {order: loop.fmpy_closed_loop(plant_fmu, controller_fmu, KP, KI, KD, order=order)[1] for order in loop.ORDERS}


def itae(y):
    return loop.metrics(loop.time_grid(), y, loop.SETPOINT)[3]


@pytest.mark.parametrize("order", ["jacobi", "pyfmi", "controller-first", "plant-first"])
def test_each_order_gives_the_sampled_loop_it_implies(runs, order):
    """Jacobi and PyFMI's order: the plant gets u_k-1 over [t_k, t_k+1];
    controller first: u_k; plant first: u_k too, the PID sampling first at
    t_1 (the oracle's docstring says each)."""
    oracle_order = "jacobi" if order == "pyfmi" else order
    y_oracle = loop.sampled_oracle(loop.time_grid(), KP, KI, KD, order=oracle_order)
    assert np.max(np.abs(runs[order] - y_oracle)) < 1e-8 * loop.SETPOINT


def test_orders_that_give_the_same_loop_and_those_that_do_not(runs):
    # PyFMI's order is Jacobi's loop to the bit: the output changes only at fmi2DoStep.
    np.testing.assert_array_equal(runs["pyfmi"], runs["jacobi"])
    # The two Gauss-Seidel orders differ only in the PID's first sample
    # (its derivative of y_1 - y_0 and integral of one step of e_0).
    assert itae(runs["plant-first"]) == pytest.approx(itae(runs["controller-first"]), rel=1e-6)
    # One step of delay against none: ITAE 0.567437 against 0.567783 um s^2.
    assert round(itae(runs["jacobi"]), 6) == 0.567437
    assert round(itae(runs["controller-first"]), 6) == 0.567783


@pytest.mark.parametrize(
    "coupling,order",
    [("jacobi", "jacobi"), ("gauss-seidel", "controller-first"), ("gauss-seidel-plant-first", "plant-first")],
)
def test_our_master_runs_the_order_it_names(runs, tmp_path, coupling, order):
    np.testing.assert_array_equal(our_master(tmp_path, coupling)["rotor_y"], runs[order])
