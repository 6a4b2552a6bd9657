#!/usr/bin/env python3
"""Reinforcement-learning style loop over levitator.gym.HoverVecEnv (no
Gymnasium needed): 16 environments stepped in one C call, a random policy
against a hand-tuned PD policy, both scored by the environment's reward.

    PYTHONPATH=python /usr/bin/python3 examples/python/rl_hover.py

The PD policy is a cascade: the fan speed that would lift the sphere
toward the set-point, w* = w_hover + kp (setpoint - y) - kd vy, then the
voltage that holds that speed in steady state (v_hover w* / w_hover) plus a
correction kw (w* - w) for the motor's lag.  Exit status 0 when it holds
every environment within 1 mm after 5 s."""
import sys

import numpy as np

import levitator.gym

N, SECONDS = 16, 5.0


def run(env, policy, seed):
    obs, info = env.reset(seed=seed)
    ret = np.zeros(env.num_envs)
    for _ in range(int(round(SECONDS / env.dt))):
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        ret += reward
    return ret, obs


def main():
    env = levitator.gym.HoverVecEnv(num_envs=N, duration=SECONDS + 1.0)
    rng = np.random.default_rng(0)

    def random_policy(obs):
        return rng.uniform(0.0, env.v_max, size=(env.num_envs, 1))

    def pd_policy(obs, kp=1000.0, kd=200.0, kw=0.02):
        y, vy, w, sp = obs[:, 0], obs[:, 1], obs[:, 2], obs[:, 3]
        w_star = env.hover_omega + kp * (sp - y) - kd * vy        # rad/s
        v = env.v_hover * w_star / env.hover_omega + kw * (w_star - w)   # V
        return v[:, None]

    r_rand, _ = run(env, random_policy, 1)
    r_pd, obs = run(env, pd_policy, 1)
    err = np.abs(obs[:, 0] - obs[:, 3])
    print("return per episode (%g s, %d envs): random %.2f, PD %.2f" %
          (SECONDS, N, r_rand.mean(), r_pd.mean()))
    print("PD: largest |y - setpoint| after %g s: %.2e m" % (SECONDS, err.max()))
    env.close()
    return 0 if err.max() < 1e-3 else 1


if __name__ == "__main__":
    sys.exit(main())
