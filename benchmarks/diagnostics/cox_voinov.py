"""How fast a viscous 2D drop can spread: the Cox-Voinov contact-line law integrated for the Table 2 drop
(docs/wettability.md, "Where the surface forces enter the step").

A 2D cap of fixed area A = pi R0^2 / 2 (the half-disc start of cases/sessile_drop_2d.yaml) has the half base
b(theta) = sqrt(A sin^2 theta / (theta - sin theta cos theta)); its contact line moves at
db/dt = sigma (theta^3 - theta_e^3) / (9 mu ln), with ln = ln(L / lambda) the usual logarithm of the outer to the
inner (slip) length.
Usage: python benchmarks/diagnostics/cox_voinov.py    (prints the angle at 0.4, 1, 3, 10 and 30 s for ln = 3, 5, 10)
"""
import math

R0, MU, SIGMA, YOUNG_DEG = 2.0e-3, 0.742, 10.8e-3, 26.08     # m, Pa s, N/m, deg (SCR780 on PTFE, PHYSICS 5)


def half_base(theta, area):
    return math.sqrt(area * math.sin(theta) ** 2 / (theta - math.sin(theta) * math.cos(theta)))


def angles(log_factor, times=(0.4, 1.0, 3.0, 10.0, 30.0), dt=1.0e-4):
    """Contact angle (deg) at ``times`` (s), explicit Euler in time from the half disc (90 deg)."""
    area, theta_e = math.pi * R0 ** 2 / 2.0, math.radians(YOUNG_DEG)
    theta, t, out, pending = math.pi / 2.0, 0.0, {}, list(times)
    while pending:
        speed = SIGMA * max(theta ** 3 - theta_e ** 3, 0.0) / (9.0 * MU * log_factor)
        slope = (half_base(theta + 1e-6, area) - half_base(theta - 1e-6, area)) / 2e-6     # db/dtheta < 0
        theta += speed / slope * dt
        t += dt
        if t >= pending[0]:
            out[pending.pop(0)] = math.degrees(theta)
    return out


if __name__ == "__main__":
    for log_factor in (3.0, 5.0, 10.0):
        print(f"ln = {log_factor:g}: " + ", ".join(f"{deg:.1f} deg at {t:g} s" for t, deg in angles(log_factor).items()))
