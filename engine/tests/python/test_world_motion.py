"""Single-grain motion through the World: free fall, rest on a plane, rolling and sliding down an incline."""

import math

import numpy as np
import pytest

import vtap_engine as ve

R = 1e-3
G = 9.81


def make_world(restitution=0.5, friction=0.5, gravity=(0.0, 0.0, -G), model="hertz_mindlin", rolling_friction=0.0):
    w = ve.World(contact_model=model, gravity_mps2=gravity, seed=1, threads=1)
    m = w.add_material(density_kgpm3=2500.0, youngs_modulus_pa=1e8, poisson_ratio=0.3, restitution=restitution,
                       friction=friction, rolling_friction=rolling_friction)
    return w, m


# Velocity Verlet integrates constant acceleration exactly, so only rounding separates the engine from the
# parabola: 1e-9 relative (a wrong half-kick would be off by g dt t / 2, ~1e-4 relative here).
def test_free_fall_follows_parabola():
    w, m = make_world()
    z0, vx, vz0 = 1.0, 0.3, 2.0
    w.add_sphere((0.0, 0.0, z0), R, material=m, velocity_mps=(vx, 0.0, vz0), angular_velocity_radps=(0.0, 0.0, 5.0))
    w.dt_s = 0.5 * w.critical_dt_s()
    for _ in range(5):
        w.step(20000)
        t = w.time_s
        assert w.positions[0, 2] == pytest.approx(z0 + vz0 * t - 0.5 * G * t * t, rel=1e-9)
        assert w.positions[0, 0] == pytest.approx(vx * t, rel=1e-9)
        assert w.velocities[0, 2] == pytest.approx(vz0 - G * t, rel=1e-9, abs=1e-12)
        assert w.angular_velocities[0, 2] == 5.0  # no torque: spin untouched


# A grain set down on a plane settles (damped, e = 0.5) and then stays: after settling its speed must be tiny and
# its height constant. 1e-7 m/s is ~1e-6 of the speed it would gain in one free-fall millisecond; 1e-10 m is
# ~1e-3 of the static Hertz overlap (~1.3e-7 m) — jitter or a slow sink (missing force, sign error) exceeds both.
def test_sphere_resting_on_plane_stays_still():
    w, m = make_world()
    w.add_plane(point_m=(0, 0, 0), normal=(0, 0, 1), material=m)
    w.add_sphere((0.0, 0.0, R), R, material=m)
    w.dt_s = 0.5 * w.critical_dt_s()
    w.step(int(0.05 / w.dt_s))
    z_settled = w.positions[0, 2]
    speeds = []
    for _ in range(50):
        w.step(1000)
        speeds.append(w.max_speed_mps())
    assert max(speeds) < 1e-7
    assert abs(w.positions[0, 2] - z_settled) < 1e-10
    assert abs(w.positions[0, 0]) < 1e-12 and abs(w.positions[0, 1]) < 1e-12
    # the contact carries the weight
    mass = w.masses[0]
    assert w.wall_contacts()["normal_force_n"][0] == pytest.approx(mass * G, rel=1e-6)


def downhill_acceleration(theta_deg, mu, model="hertz_mindlin"):
    """Sphere set on a plane tilted by theta (downhill = -(cos t, 0, sin t)); slope of its downhill speed."""
    th = math.radians(theta_deg)
    n = np.array([-math.sin(th), 0.0, math.cos(th)])
    downhill = -np.array([math.cos(th), 0.0, math.sin(th)])
    w, m = make_world(restitution=0.5, friction=mu, model=model)
    w.add_plane(point_m=(0, 0, 0), normal=tuple(n), material=m)
    w.add_sphere(tuple(n * R * 0.99999), R, material=m)
    w.dt_s = 0.5 * w.critical_dt_s()
    w.step(int(0.005 / w.dt_s))  # let the contact's normal and tangential springs settle
    times, speeds, spins = [], [], []
    for _ in range(40):
        w.step(int(0.001 / w.dt_s))
        times.append(w.time_s)
        speeds.append(float(w.velocities[0] @ downhill))
        spins.append(float(w.angular_velocities[0, 1]))
    a = np.polyfit(times, speeds, 1)[0]
    return a, np.array(speeds), np.array(spins), w


# Rolling without slip (tan theta < 7/2 mu): a = 5/7 g sin theta, and the contact point stays at rest (v = omega r).
# Sliding (tan theta > 7/2 mu): a = g (sin theta - mu cos theta). Tolerance 1 %: the static overlap (~1e-4 r) and
# the lever arm change a by < 0.1 %; the tangential spring's small oscillation averages out over 40 ms of fitting.
@pytest.mark.parametrize("model", ["hertz_mindlin", "linear"])
def test_rolling_without_slip_down_incline(model):
    theta, mu = 20.0, 0.5
    assert math.tan(math.radians(theta)) < 3.5 * mu
    a, speeds, spins, _ = downhill_acceleration(theta, mu, model)
    assert a == pytest.approx(5.0 / 7.0 * G * math.sin(math.radians(theta)), rel=0.01)
    # no slip: omega r = v (rolling downhill, -x direction: spin about -y)
    assert np.allclose(-spins * R, speeds, rtol=0.01, atol=1e-4)


@pytest.mark.parametrize("model", ["hertz_mindlin", "linear"])
def test_sliding_down_incline(model):
    theta, mu = 40.0, 0.1
    th = math.radians(theta)
    assert math.tan(th) > 3.5 * mu
    a, speeds, spins, _ = downhill_acceleration(theta, mu, model)
    assert a == pytest.approx(G * (math.sin(th) - mu * math.cos(th)), rel=0.01)
    # sliding: the spin grows at 5 mu g cos(theta) / (2 r) (friction torque over I), slower than rolling would need
    assert (-spins[-1] * R) < 0.9 * speeds[-1]


def rolling_speeds(mu_r, model="hertz_mindlin", v0=0.1):
    """A grain set rolling without slip along a flat floor (+x at v0, spin v0 / r about +y); its speed every ms."""
    w, m = make_world(model=model, rolling_friction=mu_r)
    w.add_plane(point_m=(0, 0, 0), normal=(0, 0, 1), material=m)
    w.add_sphere((0.0, 0.0, R * 0.99999), R, material=m, velocity_mps=(v0, 0.0, 0.0),
                 angular_velocity_radps=(0.0, v0 / R, 0.0))
    w.dt_s = 0.5 * w.critical_dt_s()
    w.step(int(0.005 / w.dt_s))  # let the contact's normal and tangential springs settle
    times, speeds = [], []
    for _ in range(40):
        w.step(int(0.001 / w.dt_s))
        times.append(w.time_s)
        speeds.append(float(w.velocities[0, 0]))
    return np.array(times), np.array(speeds)


# Rolling resistance (model A, |M| = mu_r r F_n against the rolling): with the no-slip constraint the grain slows
# at a = 5/7 mu_r g (m a = F_t, I a / r = -F_t r - mu_r r m g). Without it nothing dissipates a rolling grain: the
# normal overlap is steady (no normal damping) and the contact point sticks (no sliding), so it keeps its speed.
# That is why fines wedged between a coarse grain and the wall of a tri-modal bed roll to and fro for seconds at
# ~0.1 m/s with their energy constant to 1e-5 (a groove is a pendulum track; measured in session 15). Tolerance:
# 0.5 % on the slope (the static overlap, ~1e-4 r, shortens the lever arm; both laws come within 3e-5); without
# rolling resistance the speed changes by less than 1e-4 of itself over the 40 ms (measured: < 1e-11).
@pytest.mark.parametrize("model", ["hertz_mindlin", "linear"])
def test_rolling_resistance_slows_a_rolling_grain_at_five_sevenths_mu_r_g(model):
    mu_r = 0.01
    times, speeds = rolling_speeds(mu_r, model)
    a = np.polyfit(times, speeds, 1)[0]
    assert a == pytest.approx(-5.0 / 7.0 * mu_r * G, rel=0.005)
    _, free = rolling_speeds(0.0, model)
    assert np.ptp(free) < 1e-4 * free[0] and free[0] == pytest.approx(0.1, rel=1e-3)


# Flux plane: every grain falling through z = 0 is counted once with its mass; a grain thrown back up through the
# plane is subtracted (net flux). Exact integers / sums: nothing to tolerate but float summation order (1e-12).
def test_flux_plane_counts_net_downward_crossings():
    w, m = make_world()
    rng = np.random.default_rng(2)
    n = 50
    xyz = np.column_stack([np.arange(n) * 3 * R, np.zeros(n), rng.uniform(0.001, 0.03, n)])
    radii = rng.uniform(0.5 * R, R, n)
    w.add_spheres(xyz, radii, material=m, velocities_mps=np.tile([0.0, 0.0, -0.5], (n, 1)))
    w.add_sphere((-0.01, 0, -0.001), R, material=m, velocity_mps=(0, 0, 0.3))  # rises through, then falls back
    w.add_flux_plane(z_m=0.0)
    w.dt_s = w.critical_dt_s()
    w.step(int(0.02 / w.dt_s))  # the riser is above the plane, the others not all through yet
    below = (w.positions[:n, 2] < 0).sum()
    assert 0 < below < n
    assert w.flux_count() == below - 1
    w.step(int(0.08 / w.dt_s))
    assert w.flux_count() == n  # the riser went up (-1) and came back down (+1)
    assert w.flux_mass_kg() == pytest.approx(w.masses[:n].sum(), rel=1e-12)


# A bed riding on a moving plate: the plate (and every wall) moves with the container trajectory, the grains follow
# through the wall contacts (wall velocity in v_rel), and since the whole bed translates rigidly the detector must not
# rebuild. The plate rises 2 mm in 0.1 s (smooth Hermite); tolerance: grains stay within 1e-6 m of riding exactly
# (the static overlap changes with the acceleration, ~1e-8 m).
def test_bed_rides_on_moving_container_without_rebuilds():
    w, m = make_world()
    w.add_plane(point_m=(0, 0, 0), normal=(0, 0, 1), material=m)
    for k in range(5):
        for j in range(5):
            w.add_sphere(((k - 2) * 2.1 * R, (j - 2) * 2.1 * R, R), R, material=m)
    w.dt_s = 0.5 * w.critical_dt_s()
    w.step(int(0.02 / w.dt_s))  # settle on the plate
    z_rest = w.positions[:, 2].copy()
    rebuilds = w.detector_stats()["rebuilds"]
    t0 = w.time_s
    w.set_container_trajectory([t0, t0 + 0.05, t0 + 0.1], [0.0, 0.001, 0.002], [0.0, 0.02, 0.0])
    w.step(int(0.06 / w.dt_s))
    assert w.container_offset_m[2] == pytest.approx(w.positions[0, 2] - z_rest[0], abs=1e-6)
    assert w.container_velocity_mps[2] > 0.015
    w.step(int(0.06 / w.dt_s))
    assert list(w.container_offset_m) == [0.0, 0.0, 0.002]  # after the last knot: held
    assert np.allclose(w.positions[:, 2] - z_rest, 0.002, atol=1e-6)
    assert w.detector_stats()["rebuilds"] == rebuilds
