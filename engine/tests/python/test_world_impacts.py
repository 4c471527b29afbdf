"""Binary impacts through the World: Hertz theory, restitution, oblique impacts, energy conservation.

Everything runs through the public Python API (vtap_engine.World), so the step loop, the wall and pair code paths,
the lever arms and the integrator are all exercised, not just the contact law.
"""

import math

import numpy as np
import pytest

import vtap_engine as ve

RHO = 2500.0
E = 1e8
NU = 0.3
R = 1e-3


def sphere_mass(r=R, rho=RHO):
    return rho * 4.0 / 3.0 * math.pi * r**3


def e_star_pair():
    """E* of two grains of the same material (1/E* = 2 (1 - nu^2) / E); also sphere-wall with the same material."""
    return E / (2.0 * (1.0 - NU**2))


def hertz_theory(v, m_eff, r_eff):
    """Johnson (1985) sec. 11.4, elastic head-on impact at speed v: (max overlap, max force, contact duration)."""
    es = e_star_pair()
    delta = (15.0 * m_eff * v**2 / (16.0 * es * math.sqrt(r_eff))) ** 0.4
    force = 4.0 / 3.0 * es * math.sqrt(r_eff) * delta**1.5
    duration = 2.9432 * delta / v  # 2 (2/5) B(2/5, 1/2) = 2.9432
    return delta, force, duration


def make_world(model, restitution, friction=0.0, gravity=(0.0, 0.0, 0.0), threads=1):
    w = ve.World(contact_model=model, gravity_mps2=gravity, seed=1, threads=threads)
    m = w.add_material(density_kgpm3=RHO, youngs_modulus_pa=E, poisson_ratio=NU, restitution=restitution,
                       friction=friction)
    return w, m


def run_contact(w, contacts_of, max_steps=200000):
    """Step one at a time through one contact; returns (overlaps, forces) per step while in contact."""
    overlaps, forces = [], []
    started = False
    for _ in range(max_steps):
        w.step(1)
        c = contacts_of(w)
        if len(c["overlap_m"]):
            started = True
            overlaps.append(float(c["overlap_m"].max()))
            forces.append(float(c["normal_force_n"].max()))
        elif started:
            return np.array(overlaps), np.array(forces)
    raise AssertionError("contact did not end")


def pair_impact(model, restitution, v=0.5, dt_fraction=0.5, friction=0.0):
    """Two equal spheres approaching head-on along x at relative speed v, gap 0.01 r at the start."""
    w, m = make_world(model, restitution, friction)
    gap = 0.01 * R
    w.add_sphere((-R - gap / 2, 0, 0), R, material=m, velocity_mps=(v / 2, 0, 0))
    w.add_sphere((R + gap / 2, 0, 0), R, material=m, velocity_mps=(-v / 2, 0, 0))
    w.dt_s = dt_fraction * w.critical_dt_s()
    overlaps, forces = run_contact(w, lambda w: w.contacts())
    v_after = w.velocities[1, 0] - w.velocities[0, 0]
    return w, overlaps, forces, v_after / v


def plane_impact(model, restitution, v=0.5, dt_fraction=0.5):
    """A sphere falling (no gravity) onto the plane z = 0 at speed v."""
    w, m = make_world(model, restitution)
    w.add_plane(point_m=(0, 0, 0), normal=(0, 0, 1), material=m)
    w.add_sphere((0, 0, R * 1.01), R, material=m, velocity_mps=(0, 0, -v))
    w.dt_s = dt_fraction * w.critical_dt_s()
    overlaps, forces = run_contact(w, lambda w: w.wall_contacts())
    return w, overlaps, forces, w.velocities[0, 2] / v


# Tolerance 2 % (brief): with dt = critical/20 the contact spans >= 400 steps, so sampling the peak and counting
# steps in contact err by < 0.3 %; the remaining budget covers the lever arm and float noise. A wrong E*, R*, m*
# or a 3/2 exponent error would be off by far more than 2 %.
@pytest.mark.parametrize("geometry", ["pair", "plane"])
def test_elastic_hertz_impact_matches_theory(geometry):
    v = 0.5
    if geometry == "pair":
        w, overlaps, forces, ratio = pair_impact("hertz_mindlin", 1.0, v=v, dt_fraction=0.05)
        m_eff, r_eff = sphere_mass() / 2, R / 2
    else:
        w, overlaps, forces, ratio = plane_impact("hertz_mindlin", 1.0, v=v, dt_fraction=0.05)
        m_eff, r_eff = sphere_mass(), R
    delta, force, duration = hertz_theory(v, m_eff, r_eff)
    assert len(overlaps) > 300
    assert overlaps.max() == pytest.approx(delta, rel=0.02)
    assert forces.max() == pytest.approx(force, rel=0.02)
    assert len(overlaps) * w.dt_s == pytest.approx(duration, rel=0.02)
    assert abs(ratio) == pytest.approx(1.0, rel=0.01)


# Tolerance 1 % (brief) at the dt users run with (half the stable limit): the laws' damping constants are solved for
# the requested e, and the stable limit resolves a contact finely enough for velocity Verlet to keep it.
@pytest.mark.parametrize("model", ["linear", "hertz_mindlin"])
@pytest.mark.parametrize("geometry", ["pair", "plane"])
@pytest.mark.parametrize("e", [0.2, 0.4, 0.6, 0.8, 1.0])
def test_restitution_matches_requested(model, geometry, e):
    # both ratios are rebound speed over impact speed (separating velocity / approach speed)
    if geometry == "pair":
        _, _, _, ratio = pair_impact(model, e)
    else:
        _, _, _, ratio = plane_impact(model, e)
    assert ratio == pytest.approx(e, rel=0.01)


# Energy: e = 1, no friction, a sphere bouncing on a plane under gravity for 1e5 steps. Velocity Verlet is
# symplectic, so the energy error stays bounded (no drift); 0.1 % (brief) of the total is far above the bounded
# oscillation and far below what a first-order integrator (Euler) would drift (several % over ~20 bounces).
@pytest.mark.parametrize("model", ["linear", "hertz_mindlin"])
def test_energy_conserved_bouncing_sphere(model):
    g = 9.81
    w, m = make_world(model, 1.0, friction=0.0, gravity=(0, 0, -g))
    w.add_plane(point_m=(0, 0, 0), normal=(0, 0, 1), material=m)
    w.add_sphere((0, 0, 2 * R), R, material=m)
    w.dt_s = 0.5 * w.critical_dt_s()
    mass = sphere_mass()

    def energy():
        return w.kinetic_energy_j() + mass * g * w.positions[0, 2]

    e0 = energy()
    samples = []
    bounces = 0
    in_contact = False
    for _ in range(1000):
        w.step(100)
        touching = len(w.wall_contacts()["particle"]) > 0
        if touching and not in_contact:
            bounces += 1
        in_contact = touching
        if not touching:  # free flight: no elastic energy stored
            samples.append(energy())
    assert w.step_count == 100000
    assert bounces >= 3
    drift = max(abs(s - e0) for s in samples) / e0
    assert drift < 1e-3


def oblique_plane_impact(model, e, mu, v_n, v_t, dt_fraction=0.2):
    """Sphere hitting the plane z = 0 with normal speed v_n and tangential speed v_t (x), no spin, no gravity.
    Returns (v_x, omega_y, v_z) after the impact."""
    w, m = make_world(model, e, friction=mu)
    w.add_plane(point_m=(0, 0, 0), normal=(0, 0, 1), material=m)
    w.add_sphere((0, 0, R * 1.002), R, material=m, velocity_mps=(v_t, 0, -v_n))
    w.dt_s = dt_fraction * w.critical_dt_s()
    run_contact(w, lambda w: w.wall_contacts())
    return w.velocities[0, 0], w.angular_velocities[0, 1], w.velocities[0, 2]


# Sliding throughout (v_t > 7/2 mu (1 + e) v_n): the tangential impulse is mu times the normal one, so
# delta v_t = mu (1 + e) v_n and the spin gained is omega = 5 delta v_t / (2 r) (impulse about the centre over
# I = 2/5 m r^2; the contact point is below the centre, so a +x impulse deficit spins the sphere about +y).
# Tolerance 2 %: the lever arm r - delta/2 differs from r by ~0.1 %, the rest is dt resolution.
@pytest.mark.parametrize("model", ["linear", "hertz_mindlin"])
@pytest.mark.parametrize("e", [0.5, 0.9])
def test_oblique_impact_sliding_regime(model, e):
    mu, v_n, v_t = 0.3, 0.4, 2.0
    assert v_t > 3.5 * mu * (1 + e) * v_n
    vx, wy, vz = oblique_plane_impact(model, e, mu, v_n, v_t)
    dv_t = v_t - vx
    assert vz == pytest.approx(e * v_n, rel=0.01)
    assert dv_t == pytest.approx(mu * (1 + e) * v_n, rel=0.02)
    assert wy == pytest.approx(5 * dv_t / (2 * R), rel=0.02)


# Sticking regime, linear law, e = 1, small tangential speed: the contact point's tangential velocity then
# oscillates with omega_t = sqrt(k_t (1/m + r^2/I)) = sqrt(7 k_t / (2 m)) while the normal contact lasts
# pi / omega_n, omega_n = sqrt(k_n / m); so it leaves with v_c' = v_c cos(pi omega_t / omega_n) and
# omega_t / omega_n = sqrt(7/2 k_t/k_n), k_t/k_n = 2 (1 - nu) / (2 - nu) (Maw, Barber & Fawcett 1976 in the
# no-slip limit; Thornton & Yin 1991). v_t / v_n = 0.02 mu keeps the Coulomb cap out of play except in a short
# window at the very end. v_n = 0.05 m/s keeps delta/r ~ 0.2 %: the torque arm r - delta/2 shortens the arm and
# the cosine amplifies that ~4x. Tolerance 3 %: the end window and the arm.
def test_oblique_impact_sticking_regime_linear():
    mu, v_n, v_t = 0.5, 0.05, 0.0005
    vx, wy, vz = oblique_plane_impact("linear", 1.0, mu, v_n, v_t, dt_fraction=0.05)
    ratio = math.sqrt(3.5 * 2 * (1 - NU) / (2 - NU))
    expected_vc = v_t * math.cos(math.pi * ratio)
    vc_after = vx - wy * R  # contact point velocity: v + omega x (-r z) = v_x - omega_y r (x component)
    assert vc_after == pytest.approx(expected_vc, rel=0.03)
    # the tangential impulse stayed below the Coulomb limit (not sliding)
    assert abs(v_t - vx) < 0.5 * mu * 2 * v_n
    # angular momentum about the contact point is conserved: m r (v_t - v_x) = I omega_y (1.5 %: the torque arm is
    # r - delta/2, delta/r ~ 2 % at the peak)
    assert (v_t - vx) == pytest.approx(0.4 * R * wy, rel=0.015)
