"""levitator.VecSimulation: n independent simulations of one scene, stepped
together in one call into C (levitator/session.h, lev_vec_*)."""
import array
import ctypes
import math
import threading

from . import _lib
from ._lib import ClosedError, Error, SceneError, STATE_DIM, STATE_FIELDS, np
from .sim import _NAN

__all__ = ["VecSimulation"]


class VecSimulation(_lib.Handle):
    """n independent simulations of `scene` (with the overrides `set`, as
    Simulation), stepped in one foreign call per step of all of them.

    Seeds: simulation i is seeded from (seed, i, its episode) at each reset
    (lev_vec_seed: splitmix64), so one seed gives n different, reproducible
    runs, and every episode after an autoreset new noise.

    Observations are arrays of shape (n, STATE_DIM), columns in
    STATE_FIELDS order (the same as Simulation.state): numpy float64 arrays
    when numpy is present, else array.array("d") of n * STATE_DIM (row-major).
    Statuses: RUNNING (0), ENDED (1, the scene's duration reached), FAILED
    (2, a blow-up), RESET (3, reset by this step: autoreset or reset_mask).

    Thread-safe per instance (a lock serialises calls)."""

    FIELDS = STATE_FIELDS
    DIM = STATE_DIM
    COL = {name: k for k, name in enumerate(STATE_FIELDS)}
    RUNNING, ENDED, FAILED, RESET = _lib.RUNNING, _lib.ENDED, _lib.FAILED, _lib.RESET
    _FREE = "lev_vec_close"   # close(), `with`, collection: _lib.Handle

    def __init__(self, scene, n, set=None, seed=0, autoreset=False):
        lib = _lib.load()
        self._lib = lib
        self._handle = None
        self._lock = threading.Lock()
        n = int(n)
        if n < 1:
            raise ValueError("levitator: n = %d simulations: must be >= 1" % n)
        self.n = n
        self.autoreset = bool(autoreset)
        path = _lib.encode(scene, "the scene path")
        arr, k = _lib.overrides(set)
        err = ctypes.create_string_buffer(2048)
        h = lib.lev_vec_open(path, arr, k, n, int(seed) & (2 ** 64 - 1), err, ctypes.sizeof(err))
        if not h:
            msg = err.value.decode(errors="replace")
            raise (SceneError if ":" in msg and "n =" not in msg else Error)(msg)
        self._handle = ctypes.c_void_p(h)
        self._err = err
        s0 = lib.lev_vec_session(self._handle, 0)
        f = _lib.Facts()
        lib.lev_session_facts(s0, ctypes.byref(f))
        self._facts = f
        self.dt, self.duration, self.v_max = f.dt, f.duration, f.v_max
        self.hover_voltage, self.travel, self.total_steps = f.hover_voltage, f.travel, f.steps
        self.linear_model = _lib.linear_model(f)
        # buffers for the foreign calls
        if np is not None:
            self._obs = np.zeros((n, STATE_DIM), dtype=np.float64)
            self._status = np.zeros(n, dtype=np.uint8)
            self._volts = np.zeros(n, dtype=np.float64)
            self._mask = np.zeros(n, dtype=np.uint8)
            D, U8 = ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_uint8)
            self._p_obs = self._obs.ctypes.data_as(D)
            self._p_status = self._status.ctypes.data_as(U8)
            self._p_volts = self._volts.ctypes.data_as(D)
            self._p_mask = self._mask.ctypes.data_as(U8)
        else:
            self._obs = array.array("d", bytes(8 * n * STATE_DIM))
            self._status = array.array("B", bytes(n))
            self._volts = array.array("d", bytes(8 * n))
            self._mask = array.array("B", bytes(n))
            self._p_obs = self._ptr(self._obs, ctypes.c_double)
            self._p_status = self._ptr(self._status, ctypes.c_uint8)
            self._p_volts = self._ptr(self._volts, ctypes.c_double)
            self._p_mask = self._ptr(self._mask, ctypes.c_uint8)
        self._step = lib.lev_vec_step

    @staticmethod
    def _ptr(a, ctype):
        return ctypes.cast(a.buffer_info()[0], ctypes.POINTER(ctype))

    def _h(self):
        if self._handle is None:
            raise ClosedError("levitator: the simulations are closed")
        return self._handle

    def _copy_obs(self):
        return self._obs.copy() if np is not None else array.array("d", self._obs)

    def _copy_status(self):
        return self._status.copy() if np is not None else array.array("B", self._status)

    def reset(self, seed=None, initial=None, index=None):
        """Reset every simulation (index None) or simulation `index`; returns
        the observations of all (n, DIM).  seed: a new base seed (episodes
        count from 0 again); initial: (height, speed, fan_speed) for all, or
        n rows of them (None inside: the scene's)."""
        with self._lock:
            h = self._h()
            if seed is not None:
                self._lib.lev_vec_reseed(h, int(seed) & (2 ** 64 - 1))
            rows = self.n if index is None else 1
            ini = None
            if initial is not None:
                vals = list(initial)
                if vals and not hasattr(vals[0], "__len__"):
                    vals = [vals] * rows
                if len(vals) != rows:
                    raise ValueError("levitator: initial: %d rows for %d simulations"
                                     % (len(vals), rows))
                flat = []
                for r in vals:
                    r = list(r)
                    if len(r) != 3:
                        raise ValueError("levitator: initial: (height, speed, fan_speed) rows")
                    flat += [_NAN if x is None else float(x) for x in r]
                ini = (ctypes.c_double * len(flat))(*flat)
            i = -1 if index is None else int(index)
            if not -1 <= i < self.n or (index is not None and i < 0):
                raise IndexError("levitator: index %r: must be in [0, %d)" % (index, self.n))
            out = (ctypes.c_double * (STATE_DIM * rows))()
            if self._lib.lev_vec_reset(h, i, ini, out, self._err, ctypes.sizeof(self._err)):
                msg = self._err.value.decode(errors="replace")
                raise (ValueError if "initial" in msg else Error)(msg)
            lo = 0 if index is None else i
            for r in range(rows):
                self._status[lo + r] = _lib.RUNNING
                for c in range(STATE_DIM):
                    self._obs[(lo + r) * STATE_DIM + c if np is None else (lo + r, c)] = \
                        out[r * STATE_DIM + c]
            return self._copy_obs()

    def step(self, volts=None, n_steps=1, reset_mask=None, initial=None):
        """Hold volts[i] (V; a scalar for all; None or NaN: the scene's input)
        over n_steps steps of every running simulation, in one call.
        Simulations with reset_mask[i] true, and with autoreset those ENDED or
        FAILED before this call, are reset instead (status RESET), from
        initial[i] = (height, speed, fan_speed) when given (an (n, 3) array;
        NaN: the scene's).  Returns (observations (n, DIM), statuses (n,)),
        fresh arrays."""
        with self._lock:
            h = self._h()
            self._fill(self._volts, volts)
            mask = None
            if reset_mask is not None:
                self._fill(self._mask, reset_mask, integer=True)
                mask = self._p_mask
            ini = None
            if initial is not None:
                flat = [float("nan") if x is None else float(x)
                        for row in initial for x in row]
                if len(flat) != 3 * self.n:
                    raise ValueError("levitator: initial: (n, 3) values")
                ini = (ctypes.c_double * len(flat))(*flat)
            self._step(h, self._p_volts, int(n_steps), mask, ini, self.autoreset, self._p_obs,
                       self._p_status)
            return self._copy_obs(), self._copy_status()

    def render(self, i=0, format=None):
        """Simulation i drawn as Simulation.render does."""
        from .sim import _render_session
        with self._lock:
            s = self._lib.lev_vec_session(self._h(), int(i))
            if not s:
                raise IndexError("levitator: index %r: must be in [0, %d)" % (i, self.n))
            return _render_session(self._lib, s, format)

    def _fill(self, buf, values, integer=False):
        n = self.n
        if values is None:
            values = _NAN if not integer else 0
        if np is not None:
            a = np.asarray(values, dtype=buf.dtype) if not integer else \
                np.asarray(values).astype(np.uint8)
            if a.ndim == 0:
                buf[:] = a
            elif a.shape != (n,):
                raise ValueError("levitator: %d values for %d simulations" % (a.size, n))
            else:
                buf[:] = a
            return
        if isinstance(values, (int, float)):
            for i in range(n):
                buf[i] = int(bool(values)) if integer else float(values)
            return
        vals = list(values)
        if len(vals) != n:
            raise ValueError("levitator: %d values for %d simulations" % (len(vals), n))
        for i, v in enumerate(vals):
            buf[i] = int(bool(v)) if integer else (_NAN if v is None else float(v))

    def error(self, i):
        """The message of simulation i's last failure."""
        with self._lock:
            return self._lib.lev_vec_error(self._h(), int(i)).decode(errors="replace")

    def column(self, obs, name):
        """One column of observations by field name (a list without numpy)."""
        k = self.COL[name]
        if np is not None:
            return obs[:, k]
        return [obs[i * STATE_DIM + k] for i in range(self.n)]

    def __len__(self):
        return self.n
