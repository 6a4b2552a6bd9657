"""levitator.gym's contract without Gymnasium (not packaged for Debian):
Gymnasium 1.x's Env and VectorEnv API -- spaces (shapes, dtypes, bounds),
reset(seed) -> (obs, info) reproducible, step -> (obs, reward, terminated,
truncated, info), truncation at the episode's end, termination on contact,
the next-step autoreset of vector envs, reset_mask, rgb_array render, and
the reward against the height error computed here.  Run by
tests/cli/test_python.sh."""
import sys
import unittest

import numpy as np

import levitator
import levitator.gym as lg


def pd(env):
    def policy(obs, kp=1000.0, kd=200.0, kw=0.02):
        obs = np.atleast_2d(obs)
        w_star = env.hover_omega + kp * (obs[:, 3] - obs[:, 0]) - kd * obs[:, 1]
        return (env.v_hover * w_star / env.hover_omega + kw * (w_star - obs[:, 2]))[:, None]
    return policy


class TestHoverEnv(unittest.TestCase):
    def test_spaces(self):
        env = lg.HoverEnv()
        self.assertEqual(env.observation_space.shape, (5,))
        self.assertEqual(env.action_space.shape, (1,))
        self.assertEqual(env.observation_space.dtype, np.float32)
        self.assertEqual(env.action_space.dtype, np.float32)
        self.assertEqual(float(env.action_space.low[0]), 0.0)
        self.assertEqual(float(env.action_space.high[0]), 9.0)   # motor.v_max
        self.assertEqual(env.metadata["render_modes"], ["rgb_array"])
        self.assertAlmostEqual(env.metadata["render_fps"], 100.0)
        env.action_space.seed(3)
        for _ in range(20):
            a = env.action_space.sample()
            self.assertTrue(env.action_space.contains(a))
        self.assertFalse(env.action_space.contains(np.array([9.5], np.float32)))
        if not lg.HAVE_GYMNASIUM:
            self.assertIsInstance(env.observation_space, lg.Box)

    def test_reset_step_contract(self):
        env = lg.HoverEnv(duration=0.5)
        with self.assertRaises(RuntimeError):
            env.step([3.2])   # before reset
        obs, info = env.reset(seed=7)
        self.assertEqual((obs.shape, obs.dtype), ((5,), np.float32))
        self.assertTrue(env.observation_space.contains(obs))
        self.assertEqual(info["t"], 0.0)
        self.assertEqual(float(obs[3]), np.float32(env.default_setpoint))
        out = env.step(np.array([3.3], np.float32))
        self.assertEqual(len(out), 5)
        obs, reward, terminated, truncated, info = out
        self.assertIsInstance(reward, float)
        self.assertIs(terminated, False)
        self.assertIs(truncated, False)
        self.assertAlmostEqual(info["t"], 0.01, places=12)   # frame_skip 10 x dt 1 ms
        self.assertTrue(env.observation_space.contains(obs))
        # the reward: -|y - setpoint| (m) of the true height
        self.assertAlmostEqual(reward, -abs(float(obs[0]) - env.default_setpoint), places=6)
        n = 1
        while not (terminated or truncated):
            obs, reward, terminated, truncated, info = env.step([3.2])
            n += 1
        self.assertEqual((n, truncated, terminated, info["reason"]), (50, True, False, "end"))
        with self.assertRaises(RuntimeError):
            env.step([3.2])   # after the end, before reset

    def test_seeding_reproducible(self):
        env = lg.HoverEnv(scene="scenes/wall_contact.yaml", duration=1.0)
        def episode(seed):
            obs, _ = env.reset(seed=seed)
            out = [obs]
            for k in range(30):
                out.append(env.step([3.0 + 0.02 * k])[0])
            return np.array(out)
        a, b, c = episode(11), episode(11), episode(12)
        np.testing.assert_array_equal(a, b)
        self.assertFalse(np.array_equal(a, c))
        self.assertNotEqual(float(a[0, 0]), float(c[0, 0]))   # random start heights differ

    def test_terminate_on_contact(self):
        env = lg.HoverEnv(terminate_on_contact=True, random_start=False, duration=5.0)
        env.reset(seed=0)
        for k in range(400):   # motor off: the sphere falls onto the grille
            obs, reward, terminated, truncated, info = env.step([0.0])
            if terminated:
                break
        self.assertTrue(terminated)
        self.assertFalse(truncated)
        self.assertEqual(info["reason"], "contact")
        self.assertEqual(info["contacts"] & 1, 1)

    def test_options_and_render(self):
        env = lg.HoverEnv(render_mode="rgb_array",
                          set={"render.width": 96, "render.height": 64})
        obs, _ = env.reset(seed=1, options={"initial": (0.2, None, None), "setpoint": 0.3})
        self.assertAlmostEqual(float(obs[0]), 0.2, places=6)
        self.assertAlmostEqual(float(obs[3]), 0.3, places=6)
        img = env.render()
        self.assertEqual((img.shape, img.dtype), ((64, 96, 3), np.uint8))
        self.assertIsNone(lg.HoverEnv().render())   # render_mode None

    def test_pd_policy_holds_setpoint(self):
        env = lg.HoverEnv(duration=6.0)
        obs, _ = env.reset(seed=2)
        policy = pd(env)
        for _ in range(500):
            obs, r, te, tr, _ = env.step(policy(obs)[0])
        self.assertLess(abs(float(obs[0]) - env.default_setpoint), 1e-4)


class TestHoverVecEnv(unittest.TestCase):
    def test_shapes_and_reset(self):
        venv = lg.HoverVecEnv(num_envs=6, duration=1.0)
        self.assertEqual(venv.observation_space.shape, (6, 5))
        self.assertEqual(venv.action_space.shape, (6, 1))
        self.assertEqual(venv.single_observation_space.shape, (5,))
        self.assertEqual(str(getattr(venv.metadata["autoreset_mode"], "value",
                                     venv.metadata["autoreset_mode"])), "NextStep")
        obs, info = venv.reset(seed=5)
        self.assertEqual((obs.shape, obs.dtype), ((6, 5), np.float32))
        self.assertEqual(len(set(obs[:, 0].tolist())), 6)   # six random starts
        obs2, _ = venv.reset(seed=5)
        np.testing.assert_array_equal(obs, obs2)
        obs, rew, te, tr, info = venv.step(np.full((6, 1), 3.2, np.float32))
        self.assertEqual((rew.shape, te.shape, tr.shape), ((6,), (6,), (6,)))
        self.assertEqual((te.dtype, tr.dtype), (np.bool_, np.bool_))
        np.testing.assert_allclose(rew, -np.abs(obs[:, 0] - obs[:, 3]), atol=1e-6)
        for i in range(6):
            self.assertTrue(venv.single_observation_space.contains(obs[i]))

    def test_vec_equals_single_env(self):
        # sub-environment i of a vector env is a HoverEnv with the same draws:
        # check against the physics of one simulation stepped alone instead
        venv = lg.HoverVecEnv(num_envs=3, duration=1.0, random_start=False)
        obs, _ = venv.reset(seed=1)
        for _ in range(20):
            obs, *_ = venv.step(np.array([[3.0], [3.2], [3.4]]))
        for i, v in enumerate((3.0, 3.2, 3.4)):
            sim = levitator.Simulation("scenes/hover.yaml", set={"duration": 2.0})
            sim.reset()
            o = sim.step(v, n=200)
            self.assertEqual(float(obs[i, 0]), np.float32(o.y))
            self.assertEqual(float(obs[i, 2]), np.float32(o.omega))

    def test_next_step_autoreset(self):
        venv = lg.HoverVecEnv(num_envs=3, duration=0.05, terminate_on_contact=True)
        venv.reset(seed=3)
        a = np.array([[3.2], [0.0], [3.2]])   # env 1 drops onto the grille
        ended_at = {}
        for k in range(12):
            obs, rew, te, tr, info = venv.step(a)
            for i in range(3):
                if (te[i] or tr[i]) and i not in ended_at:
                    ended_at[i] = k
                    prev_end = (te[i], tr[i])
            if len(ended_at) == 3:
                break
        self.assertEqual(ended_at[0], 4)     # 5 actions of 10 ms: truncated
        self.assertEqual(ended_at[2], 4)
        # the step after the end: reset, reward 0, neither flag, t = 0
        obs, rew, te, tr, info = venv.step(a)
        self.assertEqual((info["status"][0], info["status"][2]), (3, 3))
        for i in (0, 2):
            self.assertEqual((rew[i], te[i], tr[i]), (0.0, False, False))
            self.assertEqual(info["t"][i], 0.0)
        # and it runs on from there
        obs, rew, te, tr, info = venv.step(a)
        self.assertAlmostEqual(info["t"][0], 0.01, places=12)

    def test_contact_termination_then_reset(self):
        venv = lg.HoverVecEnv(num_envs=2, duration=5.0, terminate_on_contact=True,
                              random_start=False)
        venv.reset(seed=0)
        for k in range(300):
            obs, rew, te, tr, info = venv.step(np.array([[0.0], [3.2075]]))
            if te[0]:
                break
        self.assertTrue(te[0])
        self.assertFalse(te[1] or tr[1])
        t1 = info["t"][1]
        obs, rew, te, tr, info = venv.step(np.array([[0.0], [3.2075]]))
        self.assertEqual(info["status"][0], 3)
        self.assertEqual((info["t"][0], rew[0]), (0.0, 0.0))
        self.assertAlmostEqual(info["t"][1], t1 + 0.01, places=9)   # env 1 went on

    def test_reset_mask(self):
        venv = lg.HoverVecEnv(num_envs=3, duration=1.0)
        venv.reset(seed=4)
        venv.step(np.full((3, 1), 3.2))
        obs, info = venv.reset(options={"reset_mask": np.array([False, True, False])})
        self.assertEqual([round(t, 9) for t in info["t"]], [0.01, 0.0, 0.01])

    def test_pd_policy_vec(self):
        venv = lg.HoverVecEnv(num_envs=8, duration=6.0)
        obs, _ = venv.reset(seed=9)
        policy = pd(venv)
        for _ in range(500):
            obs, *_ = venv.step(policy(obs))
        self.assertLess(float(np.abs(obs[:, 0] - obs[:, 3]).max()), 1e-4)


@unittest.skipUnless(lg.HAVE_GYMNASIUM, "Gymnasium is not installed (not packaged for Debian)")
class TestGymnasium(unittest.TestCase):   # pragma: no cover
    def test_registered(self):
        import gymnasium
        env = gymnasium.make(lg.ENV_ID)
        obs, info = env.reset(seed=0)
        self.assertEqual(obs.shape, (5,))


if __name__ == "__main__":
    unittest.main(argv=sys.argv[:1], verbosity=2)
