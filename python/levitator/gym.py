"""levitator.gym: reinforcement-learning environments with Gymnasium 1.x's API.

    import levitator.gym
    env = levitator.gym.HoverEnv()              # or gymnasium.make("levitator/Hover-v0")
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step([3.3])
    venv = levitator.gym.HoverVecEnv(num_envs=256)   # one C call steps all 256

The task: hold the sphere at a set-point height by choosing the fan
motor's voltage.

  action       [volts], float32, in [0, v_max] (values outside are clipped,
               as the simulator would).  Each action is held for frame_skip
               steps of the scene's dt (default 10 x 1 ms: a 100 Hz controller).
  observation  float32 [y, vy, omega, setpoint, v]:
                 y         m, the sphere's height (lowest point above the grille);
                           with observe="sensor" the scene's sensor reading
                           (noise, quantization, delay) instead of the truth
                 vy        m/s, its vertical speed
                 omega     rad/s, the fan's speed
                 setpoint  m, the height to hold
                 v         V, the voltage applied over the last step (in
                           [0, 2 v_max]: braking at the current limit can
                           raise it above v_max)
  reward       -|y - setpoint| (m, the true height) - action_cost * ((v - v_hover) / v_max)^2
               per action (action_cost 0 by default).
  terminated   a numerical blow-up, or, with terminate_on_contact=True, a
               contact with the grille or the cap during the action.
  truncated    the episode's duration (default 10 s of simulated time) reached.
  reset        seed: the environment's generator (numpy) and, from it, the
               simulation's seed (disturbance, sensor noise); with
               random_start (default) the initial height is drawn uniformly
               over the tube's travel, the speed 0 and the fan at hover.
               options: {"initial": (y, vy, omega)} overrides the draw,
               {"setpoint": m} this episode's set-point.
  render       render_mode "rgb_array": an (height, width, 3) uint8 frame.

Gymnasium is not packaged for Debian: when it is importable, the classes
derive from gymnasium.Env / gymnasium.vector.VectorEnv, the spaces are
gymnasium.spaces.Box and importing this module registers
"levitator/Hover-v0"; without it the same classes work on their own with
the minimal Box below (low, high, shape, dtype, sample, contains, seed).
numpy is required (Debian's python3-numpy)."""
import math

from . import _lib
from ._lib import np
from .vec import VecSimulation

if np is None:   # pragma: no cover
    raise ImportError("levitator.gym needs numpy (Debian: apt-get install python3-numpy)")

try:
    import gymnasium as _gym
    from gymnasium import spaces as _spaces
    from gymnasium.vector import VectorEnv as _VectorEnvBase
    try:
        from gymnasium.vector import AutoresetMode as _AutoresetMode
        _NEXT_STEP = _AutoresetMode.NEXT_STEP
    except ImportError:   # Gymnasium 1.0
        _NEXT_STEP = "NextStep"
    _EnvBase = _gym.Env
    HAVE_GYMNASIUM = True
except ImportError:
    _gym = _spaces = None
    _EnvBase = _VectorEnvBase = object
    _NEXT_STEP = "NextStep"
    HAVE_GYMNASIUM = False

__all__ = ["HoverEnv", "HoverVecEnv", "Box", "HAVE_GYMNASIUM", "OBS_FIELDS", "ENV_ID"]

ENV_ID = "levitator/Hover-v0"
OBS_FIELDS = ("y", "vy", "omega", "setpoint", "v")
_C = VecSimulation.COL


class Box:
    """A box in R^n (Gymnasium's spaces.Box, the part the envs use): low and
    high (arrays of shape `shape`), dtype; sample() draws uniformly within
    finite bounds (normal where unbounded), contains(x) checks shape, dtype
    kind and bounds, seed(s) seeds the space's own generator."""

    def __init__(self, low, high, shape=None, dtype=np.float32):
        self.dtype = np.dtype(dtype)
        shape = tuple(shape) if shape is not None else np.shape(low)
        self.shape = shape
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), shape).copy()
        self.np_random = np.random.default_rng()

    def seed(self, seed=None):
        self.np_random = np.random.default_rng(seed)
        return [seed]

    def sample(self):
        lo, hi = self.low.astype(np.float64), self.high.astype(np.float64)
        out = self.np_random.normal(size=self.shape)
        fin = np.isfinite(lo) & np.isfinite(hi)
        out[fin] = self.np_random.uniform(lo[fin], hi[fin])
        lo_only = np.isfinite(lo) & ~np.isfinite(hi)
        out[lo_only] = lo[lo_only] + self.np_random.exponential(size=int(lo_only.sum()))
        hi_only = ~np.isfinite(lo) & np.isfinite(hi)
        out[hi_only] = hi[hi_only] - self.np_random.exponential(size=int(hi_only.sum()))
        return out.astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return (x.shape == self.shape and np.can_cast(x.dtype, self.dtype, "same_kind")
                and bool(np.all(x >= self.low)) and bool(np.all(x <= self.high)))

    __contains__ = contains

    def __repr__(self):
        return "Box(%s, %s, %s, %s)" % (self.low.min(), self.high.max(), self.shape, self.dtype)


def _box(low, high, dtype=np.float32):
    low = np.asarray(low, dtype=dtype)
    high = np.asarray(high, dtype=dtype)
    if _spaces is not None:
        return _spaces.Box(low, high, dtype=dtype)
    return Box(low, high, dtype=dtype)


def _batch_box(space, n):
    low = np.broadcast_to(space.low, (n,) + space.shape)
    high = np.broadcast_to(space.high, (n,) + space.shape)
    return _box(low, high, space.dtype)


class _Task:
    """What HoverEnv and HoverVecEnv share: the scene, the spaces, the
    observation and reward of the state columns."""

    def _setup(self, scene, set, setpoint, frame_skip, duration, random_start,
               terminate_on_contact, observe, action_cost, render_mode, n):
        if render_mode not in (None, "rgb_array"):
            raise ValueError("levitator: render_mode %r: None or \"rgb_array\"" % (render_mode,))
        if observe not in ("truth", "sensor"):
            raise ValueError("levitator: observe %r: \"truth\" or \"sensor\"" % (observe,))
        self.frame_skip = int(frame_skip)
        if self.frame_skip < 1:
            raise ValueError("levitator: frame_skip %d: must be >= 1" % self.frame_skip)
        sets = {"duration": float(duration)}
        sets.update(set or {})
        scene = scene or _lib.data_path("scenes", "hover.yaml")
        self._vec = VecSimulation(scene, n, set=sets, seed=0)
        v = self._vec
        self.dt = v.dt * self.frame_skip           # s, per action
        self.v_max, self.v_hover, self.travel = v.v_max, v.hover_voltage, v.travel
        self.hover_omega = self._vec._facts.hover_omega
        self.default_setpoint = 0.5 * self.travel if setpoint is None else float(setpoint)
        if not 0.0 <= self.default_setpoint <= self.travel:
            raise ValueError("levitator: setpoint %g m: must be within [0, %g] m"
                             % (self.default_setpoint, self.travel))
        self.random_start = bool(random_start)
        self.terminate_on_contact = bool(terminate_on_contact)
        self.observe = observe
        self.action_cost = float(action_cost)
        self.render_mode = render_mode
        self._ycol = _C["y_meas"] if observe == "sensor" else _C["y"]
        r = self._vec._facts.sphere_radius
        ylo, yhi = (-np.inf, np.inf) if observe == "sensor" else (-r, self._vec._facts.tube_length)
        self.single_observation_space = _box([ylo, -np.inf, -np.inf, 0.0, 0.0],
                                             [yhi, np.inf, np.inf, self.travel, 2.0 * self.v_max])
        self.single_action_space = _box([0.0], [self.v_max])
        self.metadata = {"render_modes": ["rgb_array"], "render_fps": 1.0 / self.dt,
                         "autoreset_mode": _NEXT_STEP}

    def _obs(self, rows, setpoint):
        o = np.empty((rows.shape[0], 5), dtype=np.float32)
        o[:, 0] = rows[:, self._ycol]
        o[:, 1] = rows[:, _C["vy"]]
        o[:, 2] = rows[:, _C["omega"]]
        o[:, 3] = setpoint
        o[:, 4] = rows[:, _C["v"]]
        return o

    def _reward(self, rows, setpoint):
        err = np.abs(rows[:, _C["y"]] - setpoint)
        cost = self.action_cost * ((rows[:, _C["v"]] - self.v_hover) / self.v_max) ** 2
        r = -(err + cost)
        return np.where(np.isfinite(r), r, -self.travel)

    def _initial(self, rng, n):
        """n rows of (y, vy, omega) for random starts, else NaN (the scene's)."""
        if not self.random_start:
            return np.full((n, 3), np.nan)
        y = rng.uniform(0.0, self.travel, size=n)
        return np.stack([y, np.zeros(n), np.full(n, self.hover_omega)], axis=1)

    def _volts(self, action, n):
        a = np.asarray(action, dtype=np.float64).reshape(n, -1)[:, 0]
        if not np.all(np.isfinite(a)):
            raise ValueError("levitator: the action must be finite volts, got %r" % (action,))
        return np.clip(a, 0.0, self.v_max)

    def _ended(self, rows, status):
        failed = status == VecSimulation.FAILED
        contact = rows[:, _C["contacts"]]
        contact = np.where(np.isfinite(contact), contact, 0).astype(np.int64)
        hit = (contact & 5) != 0 if self.terminate_on_contact else np.zeros_like(failed)
        terminated = failed | hit
        truncated = (status == VecSimulation.ENDED) & ~terminated
        return terminated, truncated


class HoverEnv(_Task, _EnvBase):
    """Hold a set-point by choosing the voltage (see the module's doc).

    HoverEnv(scene=None (scenes/hover.yaml), set=None (overrides, as
    Simulation), setpoint=None (m; half the travel), frame_skip=10,
    duration=10.0 (s), random_start=True, terminate_on_contact=False,
    observe="truth" | "sensor", action_cost=0.0, render_mode=None)."""

    def __init__(self, scene=None, set=None, setpoint=None, frame_skip=10, duration=10.0,
                 random_start=True, terminate_on_contact=False, observe="truth",
                 action_cost=0.0, render_mode=None):
        self._setup(scene, set, setpoint, frame_skip, duration, random_start,
                    terminate_on_contact, observe, action_cost, render_mode, 1)
        self.observation_space = self.single_observation_space
        self.action_space = self.single_action_space
        self.np_random = np.random.default_rng()
        self._setpoint = self.default_setpoint
        self._needs_reset = True

    def reset(self, *, seed=None, options=None):
        if seed is not None:
            self.np_random = np.random.default_rng(seed)
        options = options or {}
        self._setpoint = float(options.get("setpoint", self.default_setpoint))
        ini = self._initial(self.np_random, 1)
        if options.get("initial") is not None:
            ini = np.asarray([[np.nan if x is None else x for x in options["initial"]]], float)
        sim_seed = int(self.np_random.integers(0, 2 ** 63))
        rows = np.asarray(self._vec.reset(seed=sim_seed, initial=ini.tolist()))
        self._needs_reset = False
        return self._obs(rows, self._setpoint)[0], {"t": float(rows[0, _C["t"]])}

    def step(self, action):
        if self._needs_reset:
            raise RuntimeError("levitator: step() before reset() or after the episode ended")
        rows, status = self._vec.step(self._volts(action, 1), self.frame_skip)
        terminated, truncated = self._ended(rows, status)
        reward = float(self._reward(rows, self._setpoint)[0])
        info = {"t": float(rows[0, _C["t"]]), "contacts": int(np.nan_to_num(rows[0, _C["contacts"]]))}
        if status[0] == VecSimulation.FAILED:
            info["reason"] = "blow-up"
            info["message"] = self._vec.error(0)
        elif truncated[0]:
            info["reason"] = "end"
        elif terminated[0]:
            info["reason"] = "contact"
        if terminated[0] or truncated[0]:
            self._needs_reset = True
        obs = self._obs(np.nan_to_num(rows), self._setpoint)[0]
        return obs, reward, bool(terminated[0]), bool(truncated[0]), info

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        return self._vec.render(0)

    def close(self):
        self._vec.close()

    @property
    def unwrapped(self):
        return self


class HoverVecEnv(_Task, _VectorEnvBase):
    """num_envs HoverEnv tasks over one VecSimulation: one C call steps them
    all.  Gymnasium 1.x's vector API with its default autoreset mode,
    next-step: the step after a sub-environment's episode ended resets it
    (its action ignored) and returns its first observation with reward 0,
    terminated and truncated False.  reset(seed=s) seeds sub-environment i
    reproducibly from (s, i); options {"reset_mask": bool array} resets only
    those.  Other arguments as HoverEnv; render() draws sub-environment 0."""

    def __init__(self, num_envs=16, scene=None, set=None, setpoint=None, frame_skip=10,
                 duration=10.0, random_start=True, terminate_on_contact=False,
                 observe="truth", action_cost=0.0, render_mode=None):
        self.num_envs = int(num_envs)
        if self.num_envs < 1:
            raise ValueError("levitator: num_envs %d: must be >= 1" % self.num_envs)
        self._setup(scene, set, setpoint, frame_skip, duration, random_start,
                    terminate_on_contact, observe, action_cost, render_mode, self.num_envs)
        self.observation_space = _batch_box(self.single_observation_space, self.num_envs)
        self.action_space = _batch_box(self.single_action_space, self.num_envs)
        self.np_random = np.random.default_rng()
        self._setpoint = np.full(self.num_envs, self.default_setpoint)
        self._pending = np.zeros(self.num_envs, dtype=bool)   # ended: reset on the next step
        self._started = False

    def reset(self, *, seed=None, options=None):
        n = self.num_envs
        options = options or {}
        if seed is not None:
            self.np_random = np.random.default_rng(seed)
        mask = options.get("reset_mask")
        ini = self._initial(self.np_random, n)
        if mask is None or not self._started:
            base = int(self.np_random.integers(0, 2 ** 63))
            rows = np.asarray(self._vec.reset(seed=base, initial=ini.tolist()))
            self._pending[:] = False
        else:
            for i in np.flatnonzero(np.asarray(mask, dtype=bool)):
                self._vec.reset(index=int(i), initial=[ini[i].tolist()])
                self._pending[i] = False
            rows = np.asarray(self._vec._copy_obs())
        self._started = True
        return self._obs(rows, self._setpoint), {"t": rows[:, _C["t"]].copy()}

    def step(self, actions):
        if not self._started:
            raise RuntimeError("levitator: step() before reset()")
        n = self.num_envs
        volts = self._volts(actions, n)
        ini = self._initial(self.np_random, n) if self._pending.any() else None
        rows, status = self._vec.step(volts, self.frame_skip, reset_mask=self._pending,
                                      initial=None if ini is None else ini.tolist())
        rows = np.asarray(rows)
        was_reset = status == VecSimulation.RESET
        terminated, truncated = self._ended(rows, status)
        reward = self._reward(rows, self._setpoint)
        reward[was_reset] = 0.0
        terminated &= ~was_reset
        truncated &= ~was_reset
        # the episodes that end now are reset by the next step
        self._pending = terminated | truncated
        info = {"t": rows[:, _C["t"]].copy(), "status": np.asarray(status).copy()}
        return (self._obs(np.nan_to_num(rows), self._setpoint), reward.astype(np.float64),
                terminated, truncated, info)

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        return self._vec.render(0)

    def close(self, **kwargs):
        self._vec.close()

    @property
    def unwrapped(self):
        return self


if HAVE_GYMNASIUM:   # pragma: no cover - Gymnasium is not packaged for Debian
    try:
        _gym.register(id=ENV_ID, entry_point="levitator.gym:HoverEnv",
                      max_episode_steps=None)
    except Exception:   # registered already (a reload)
        pass
