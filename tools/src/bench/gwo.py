"""The GWO tuning of `mrf-tools bench --tuning` in numpy, vectorized over the
wolves: the same loop (the identified plant's exact steps with the current
held, the sampled PID with the derivative on the measurement, its output from
the next step on), the same ITAE (trapezoids of t |r - y| from the step on),
the same GWO (Mirjalili's: the best three seen so far lead, a from 2 to 0,
positions clipped before each evaluation), the same budget. Its random
numbers are numpy's, so its path differs from the Rust run's.

Reads the problem as JSON on stdin, prints one JSON line: the seconds of the
tuning (numpy imported and the plant built before the clock starts), its best
ITAE, and the ITAE at the `check` gains (to compare with the Rust loop's).
"""

import json
import sys
import time

import numpy as np

DIVERGED_ITAE = 1e12


def itae(gains, p):
    """The ITAE of each row of `gains` (Kp, Ki, Kd), all loops at once."""
    kp, ki, kd = gains[:, 0], gains[:, 1], gains[:, 2]
    ad_t, bd, c = p["ad_t"], p["bd"], p["c"]
    h, steps, r = p["h"], p["steps"], p["setpoint"]
    wolves = gains.shape[0]
    x = np.zeros((wolves, ad_t.shape[0]))
    integral = np.zeros(wolves)
    previous_input = None
    y = x @ c
    # Initialization: the output follows the inputs, nothing committed.
    u = kp * (r - y)
    total = np.zeros(wolves)
    last = None
    with np.errstate(all="ignore"):
        for k in range(steps + 1):
            t = k * h
            y = x @ c
            integrand = t * np.abs(r - y)
            if last is not None:
                total += 0.5 * (last + integrand) * h
            last = integrand
            if k == steps:
                break
            x = x @ ad_t + u[:, None] * bd
            error = r - y
            derivative_input = -y
            derivative = (
                0.0 if previous_input is None else kd * (derivative_input - previous_input) / h
            )
            u = kp * error + integral + derivative
            integral = integral + ki * error * h
            previous_input = derivative_input
    return np.where(np.isfinite(total), total, DIVERGED_ITAE)


def gwo(p, rng):
    lower, upper = np.array(p["lower"]), np.array(p["upper"])
    n, dim = p["population"], lower.size
    wolves = lower + rng.random((n, dim)) * (upper - lower)
    leaders = np.zeros((3, dim))
    scores = np.full(3, np.inf)
    for t in range(p["iterations"]):
        wolves = np.clip(wolves, lower, upper)
        fitness = itae(wolves, p)
        for x, f in zip(wolves, fitness):
            if f < scores[0]:
                scores[0], leaders[0] = f, x
            if scores[0] < f < scores[1]:
                scores[1], leaders[1] = f, x
            if scores[0] < f and scores[1] < f < scores[2]:
                scores[2], leaders[2] = f, x
        a = 2.0 - t * 2.0 / p["iterations"]
        hunted = np.zeros_like(wolves)
        for leader in leaders:
            r1, r2 = rng.random(wolves.shape), rng.random(wolves.shape)
            big_a, c = 2.0 * a * r1 - a, 2.0 * r2
            hunted += leader - big_a * np.abs(c * leader - wolves)
        wolves = hunted / 3.0
    return scores[0]


def main():
    p = json.load(sys.stdin)
    p["ad_t"] = np.array(p["ad"]).T.copy()
    p["bd"], p["c"] = np.array(p["bd"]), np.array(p["c"])
    check = float(itae(np.array([p["check"]]), p)[0])
    start = time.perf_counter()
    best = gwo(p, np.random.default_rng(p["seed"]))
    seconds = time.perf_counter() - start
    print(json.dumps({"seconds": seconds, "best_itae": float(best), "check_itae": check}))


main()
