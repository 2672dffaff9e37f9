"""Shallow (lubrication) model of a 2D Bingham slump on a no-slip floor, for
docs/validation.md: h_t + q_x = 0 with the Bingham film flux
q = -sign(h_x) rho g |h_x| Y^2 (3h - Y) / (6 eta_p),  Y = max(0, h - tau_y/(rho g |h_x|))
(Liu & Mei 1989, J. Fluid Mech. 207; Balmforth et al. 2006, J. Fluid Mech. 558). Its rest
shape is h^2 = 2 tau_y (L - x)/(rho g). With tau_y = 0 it reproduces Huppert's (1982)
viscous current, x_N = 1.411 (g A^3 t / (3 nu))^(1/5).

usage: python3 bingham_slump_lubrication.py ETA_PA_S END_S [TAU_Y_PA]
(the 0.1 m square block of rho = 1500 kg/m3; symmetric half, A = 0.005 m2)
"""
import sys

import numpy as np

rho, g = 1500.0, 9.81
eta = float(sys.argv[1])
t_end = float(sys.argv[2])
tau_y = float(sys.argv[3]) if len(sys.argv) > 3 else 50.0
dx = 0.002
x = np.arange(0.0, 0.4, dx) + dx / 2
h = np.where(x < 0.05, 0.1, 0.0)
t, report = 0.0, 0.5
while t < t_end - 1e-12:
    hf = 0.5 * (h[1:] + h[:-1])
    slope = (h[1:] - h[:-1]) / dx
    steep = np.abs(slope) + 1e-12
    yielded = np.clip(hf - tau_y / (rho * g * steep), 0.0, None)
    q = -np.sign(slope) * rho * g * steep / (6 * eta) * yielded**2 * (3 * hf - yielded)
    diffusivity = rho * g * hf**3 / (3 * eta)
    dt = min(0.4 * dx * dx / max(diffusivity.max(), 1e-9), report - t)
    dh = np.zeros_like(h)
    dh[:-1] -= q
    dh[1:] += q
    h += dt * dh / dx
    t += dt
    if t >= report - 1e-12:
        front = x[h > 1e-4].max() + dx / 2
        print(f"t = {t:.1f} s: half-length {front:.4f} m, centre height {h[0]:.4f} m")
        report += 0.5
area = 0.005
if tau_y > 0:
    k = 2 * tau_y / (rho * g)
    rest = (area / (2 / 3 * np.sqrt(k))) ** (2 / 3)
    print(f"rest shape: half-length {rest:.4f} m, centre height {np.sqrt(k * rest):.4f} m")
else:
    print(f"Huppert: front {1.411 * (g * area**3 * t_end / (3 * eta / rho)) ** 0.2:.4f} m")
