#!/usr/bin/env python3
"""IS-GPS-200 Table 20-IV (user algorithm for ephemeris) and the satellite clock correction
(20.3.3.3.3.1), by hand, for tests/models/test_rinex.cpp: the ECEF position and clock offset of
G05 from its record in tests/data/real/static_1m_2024-06-24/base.nav (toc 2024-06-24 10:00:00,
the record's numbers copied from the file) at GPS week 2320, 116400 s (the first observation
epoch) and 124200 s. Plain Python floats; Kepler's equation by fixed-point iteration.

    python3 tests/reference/broadcast_orbit.py
"""
import math

MU = 3.986005e14
OMEGA_E = 7.2921151467e-5
F = -4.442807633e-10

# G05 2024 06 24 10 00 00 (toc = Monday 10:00 = 86400 + 36000 s of week 2320)
toc = 86400.0 + 36000.0
af0, af1, af2 = -1.774230040610E-04, -1.364242052659E-12, 0.000000000000E+00
iode, crs, delta_n, m0 = 7.200000000000E+01, -9.821875000000E+01, 4.293035965037E-09, 1.714815412488E+00
cuc, e, cus, sqrt_a = -5.291774868965E-06, 5.927642923780E-03, 1.830980181694E-06, 5.153635631561E+03
toe, cic, omega0, cis = 1.224000000000E+05, 3.352761268616E-08, 2.520897825810E+00, -5.774199962616E-08
i0, crc, omega, omega_dot = 9.719266524177E-01, 3.536250000000E+02, 1.273307347665E+00, -8.275344701323E-09
idot, week = -2.610823036973E-10, 2320


def position_and_clock(t_week, t_tow):
    tk = (t_week - week) * 604800.0 + t_tow - toe
    a = sqrt_a ** 2
    n = math.sqrt(MU / a ** 3) + delta_n
    mk = m0 + n * tk
    ek = mk
    for _ in range(100):  # fixed point: converges for e << 1
        ek = mk + e * math.sin(ek)
    nu = math.atan2(math.sqrt(1 - e * e) * math.sin(ek), math.cos(ek) - e)
    phi = nu + omega
    du = cus * math.sin(2 * phi) + cuc * math.cos(2 * phi)
    dr = crs * math.sin(2 * phi) + crc * math.cos(2 * phi)
    di = cis * math.sin(2 * phi) + cic * math.cos(2 * phi)
    u = phi + du
    r = a * (1 - e * math.cos(ek)) + dr
    i = i0 + di + idot * tk
    xp, yp = r * math.cos(u), r * math.sin(u)
    node = omega0 + (omega_dot - OMEGA_E) * tk - OMEGA_E * toe
    x = xp * math.cos(node) - yp * math.cos(i) * math.sin(node)
    y = xp * math.sin(node) + yp * math.cos(i) * math.cos(node)
    z = yp * math.sin(i)
    dt = (t_week - week) * 604800.0 + t_tow - toc
    clock = af0 + af1 * dt + af2 * dt * dt + F * e * sqrt_a * math.sin(ek)
    return x, y, z, clock


for tow in (116400.0, 124200.0):
    x, y, z, clock = position_and_clock(2320, tow)
    print(f"week 2320 tow {tow:.1f}: ECEF {x:.4f} {y:.4f} {z:.4f} m, clock {clock:.15e} s")
