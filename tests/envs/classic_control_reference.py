"""Third opinion for classic_control_reference_test.cpp: Gymnasium's classic-control
step rules (facts in /work/shared/facts/classic_control.md) transcribed into plain
Python floats, so Python's own evaluation order, math.cos/sin and `x ** 2` (libm's
pow, as numpy scalars use) decide every rounding. Prints C++ hex-float literals of the
states after fixed action sequences; the test embeds them. Run: python3 classic_control_reference.py
"""
import math

pi = math.pi


def cartpole(s, action):
    gravity, masscart, masspole, length, force_mag, tau = 9.8, 1.0, 0.1, 0.5, 10.0, 0.02
    total_mass = masspole + masscart
    polemass_length = masspole * length
    x, x_dot, theta, theta_dot = s
    force = force_mag if action == 1 else -force_mag
    costheta, sintheta = math.cos(theta), math.sin(theta)
    temp = (force + polemass_length * (theta_dot * theta_dot) * sintheta) / total_mass
    thetaacc = (gravity * sintheta - costheta * temp) / (
        length * (4.0 / 3.0 - masspole * (costheta * costheta) / total_mass))
    xacc = temp - polemass_length * thetaacc * costheta / total_mass
    x = x + tau * x_dot
    x_dot = x_dot + tau * xacc
    theta = theta + tau * theta_dot
    theta_dot = theta_dot + tau * thetaacc
    return [x, x_dot, theta, theta_dot]


def mountaincar(s, action):
    position, velocity = s
    velocity += (action - 1) * 0.001 + math.cos(3 * position) * (-0.0025)
    velocity = min(max(velocity, -0.07), 0.07)
    position += velocity
    position = min(max(position, -1.2), 0.6)
    if position == -1.2 and velocity < 0:
        velocity = 0.0
    return [position, velocity]


def dsdt(y):
    m1 = m2 = l1 = 1.0
    lc1 = lc2 = 0.5
    I1 = I2 = 1.0
    g = 9.8
    a = y[-1]
    theta1, theta2, dtheta1, dtheta2 = y[:-1]
    d1 = m1 * lc1**2 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * math.cos(theta2)) + I1 + I2
    d2 = m2 * (lc2**2 + l1 * lc2 * math.cos(theta2)) + I2
    phi2 = m2 * lc2 * g * math.cos(theta1 + theta2 - pi / 2.0)
    phi1 = (-m2 * l1 * lc2 * dtheta2**2 * math.sin(theta2)
            - 2 * m2 * l1 * lc2 * dtheta2 * dtheta1 * math.sin(theta2)
            + (m1 * lc1 + m2 * l1) * g * math.cos(theta1 - pi / 2) + phi2)
    ddtheta2 = (a + d2 / d1 * phi1 - m2 * l1 * lc2 * dtheta1**2 * math.sin(theta2) - phi2) / (
        m2 * lc2**2 + I2 - d2**2 / d1)
    ddtheta1 = -(d2 * ddtheta2 + phi1) / d1
    return [dtheta1, dtheta2, ddtheta1, ddtheta2, 0.0]


def wrap(x, m, M):
    diff = M - m
    while x > M:
        x = x - diff
    while x < m:
        x = x + diff
    return x


def acrobot(s, action):
    y0 = list(s) + [[-1.0, 0.0, 1.0][action]]
    dt = 0.2 - 0
    dt2 = dt / 2.0
    k1 = dsdt(y0)
    k2 = dsdt([y + dt2 * k for y, k in zip(y0, k1)])
    k3 = dsdt([y + dt2 * k for y, k in zip(y0, k2)])
    k4 = dsdt([y + dt * k for y, k in zip(y0, k3)])
    ns = [y + dt / 6.0 * (a + 2 * b + 2 * c + d) for y, a, b, c, d in zip(y0, k1, k2, k3, k4)][:4]
    ns[0] = wrap(ns[0], -pi, pi)
    ns[1] = wrap(ns[1], -pi, pi)
    ns[2] = min(max(ns[2], -4 * pi), 4 * pi)
    ns[3] = min(max(ns[3], -9 * pi), 9 * pi)
    return ns


def action_at(t, n):
    # The fixed action sequence the test replays: a small LCG, so actions look random.
    return ((t * 1103515245 + 12345) >> 8) % n


def balance(s):
    # The linear controller of cart_pole_test.cpp (keeps the pole up for 500 steps).
    return 1 if s[2] + 0.5 * s[3] + 0.01 * s[0] + 0.1 * s[1] > 0 else 0


def run(name, step, start, n_actions, steps, policy=None):
    s = list(start)
    for t in range(steps):
        s = step(s, policy(s) if policy else action_at(t, n_actions))
    print(f"// {name}: {steps} steps from {start}")
    print("{" + ", ".join(x.hex() for x in s) + "}")


run("CartPole", cartpole, [0.01, -0.02, 0.03, 0.04], 2, 12)
run("CartPole balanced", cartpole, [0.01, -0.02, 0.03, 0.04], 2, 500, balance)
run("MountainCar", mountaincar, [-0.5, 0.0], 3, 200)
run("Acrobot", acrobot, [0.05, -0.03, 0.02, -0.01], 3, 500)
run("Acrobot fast", acrobot, [1.0, -2.0, 10.0, -25.0], 3, 500)
