"""levitator.Simulation: one scene, stepped by you (levitator/session.h)."""
import ctypes
import json
import math
import os
import struct
import threading

from . import _lib
from ._lib import (ClosedError, EndOfRun, Error, SceneError, SimulationError, STATE_DIM,
                   STATE_FIELDS, np)

__all__ = ["Simulation", "Observation", "State", "Frame"]

_NAN = float("nan")


class Observation:
    """The state after a step: t (s), y (m, lowest point above the grille),
    vy (m/s), omega (rad/s), i_a (A), v (V, applied over the last step),
    contacts (bits: 1 grille, 2 tube wall, 4 cap)."""
    __slots__ = ("t", "y", "vy", "omega", "i_a", "v", "contacts")

    def __init__(self, t, y, vy, omega, i_a, v, contacts):
        self.t, self.y, self.vy, self.omega = t, y, vy, omega
        self.i_a, self.v, self.contacts = i_a, v, contacts

    def __repr__(self):
        return ("Observation(t=%r, y=%r, vy=%r, omega=%r, i_a=%r, v=%r, contacts=%r)"
                % (self.t, self.y, self.vy, self.omega, self.i_a, self.v, self.contacts))


class State:
    """The full state (Simulation.state): t (s); x, z (m, the centre's offset
    from the axis) and y (m, the lowest point above the grille); vx, vy, vz
    (m/s); spin = (wx, wy, wz) (rad/s, the sphere's angular velocity); omega
    (rad/s, fan); i_a (A); v (V, applied over the last step); y_meas (m, the
    scene's sensor reading: noise, quantization, delay; NaN until its first
    reading gets through); setpoint (m, the scene's schedule, else
    initial.y); contacts (bits 1 grille, 2 wall, 4 cap) and contact_grille,
    contact_wall, contact_cap; sat_voltage, sat_current (bool)."""
    __slots__ = STATE_FIELDS

    def __init__(self, values):
        for k, v in zip(STATE_FIELDS, values):
            setattr(self, k, v)
        self.contacts = 0 if math.isnan(self.contacts) else int(self.contacts)
        self.sat_voltage = self.sat_voltage == 1.0
        self.sat_current = self.sat_current == 1.0

    spin = property(lambda self: (self.wx, self.wy, self.wz))
    contact_grille = property(lambda self: bool(self.contacts & 1))
    contact_wall = property(lambda self: bool(self.contacts & 2))
    contact_cap = property(lambda self: bool(self.contacts & 4))

    def as_dict(self):
        return {k: getattr(self, k) for k in STATE_FIELDS}

    def __repr__(self):
        return "State(%s)" % ", ".join("%s=%r" % (k, getattr(self, k)) for k in STATE_FIELDS)


class Frame:
    """An RGB image (Simulation.render(format="bytes")): width, height (px),
    data (bytes, rows top first, 3 bytes a pixel)."""
    __slots__ = ("width", "height", "data")

    def __init__(self, width, height, data):
        self.width, self.height, self.data = width, height, data

    def __repr__(self):
        return "Frame(width=%d, height=%d, %d bytes)" % (self.width, self.height, len(self.data))


def _initial_array(initial):
    """initial: None, (height, speed, fan_speed) or a dict with the keys
    y / height, vy / speed, omega / fan_speed; missing or None: the scene's."""
    if initial is None:
        return None
    if isinstance(initial, dict):
        alias = {"height": "y", "speed": "vy", "fan_speed": "omega"}
        d = {}
        for k, v in initial.items():
            k2 = alias.get(k, k)
            if k2 not in ("y", "vy", "omega"):
                raise ValueError("levitator: initial: unknown key %r (y or height, vy or "
                                 "speed, omega or fan_speed)" % (k,))
            d[k2] = v
        vals = [d.get("y"), d.get("vy"), d.get("omega")]
    else:
        vals = list(initial)
        if len(vals) != 3:
            raise ValueError("levitator: initial: (height, speed, fan_speed), got %d values"
                             % len(vals))
    return (ctypes.c_double * 3)(*[_NAN if v is None else float(v) for v in vals])


def _render_session(lib, h, format):
    """lev_session_render of session h as an RGB image (Simulation.render)."""
    if format not in (None, "numpy", "bytes"):
        raise ValueError("levitator: render format %r: None, \"numpy\" or \"bytes\"" % format)
    px = ctypes.c_void_p()
    w, hh = ctypes.c_int(), ctypes.c_int()
    if lib.lev_session_render(h, ctypes.byref(px), ctypes.byref(w), ctypes.byref(hh)) != 0:
        raise Error(lib.lev_session_error(h).decode(errors="replace"))
    rgba = ctypes.string_at(px, w.value * hh.value * 4)
    if np is not None and format != "bytes":
        a = np.frombuffer(rgba, dtype=np.uint8).reshape(hh.value, w.value, 4)
        return np.ascontiguousarray(a[:, :, :3])
    rgb = bytearray(w.value * hh.value * 3)
    for c in range(3):
        rgb[c::3] = rgba[c::4]
    return Frame(w.value, hh.value, bytes(rgb))


class Simulation(_lib.Handle):
    """One scene, stepped by you.  `set` maps dotted keys to values, as
    `levitator run --set KEY=VALUE` (applied after the file).

    Thread safety: every call takes the simulation's own lock, so one
    Simulation used from several threads is serialised; independent
    Simulations run in parallel (the C library keeps no shared state)."""

    _FREE = "lev_session_close"   # close(), `with`, collection: _lib.Handle

    def __init__(self, scene, set=None):
        lib = _lib.load()
        self._lib = lib
        self._handle = None
        self._lock = threading.Lock()
        self._scene = os.path.abspath(os.fsdecode(scene)) if scene else scene
        self._set = dict(set or {})
        path = _lib.encode(scene, "the scene path")
        arr, n = _lib.overrides(set)
        self._err = ctypes.create_string_buffer(2048)
        h = lib.lev_session_open(path, arr, n, self._err, ctypes.sizeof(self._err))
        if not h:
            raise SceneError(self._err.value.decode(errors="replace"))
        self._handle = ctypes.c_void_p(h)
        self._obs = _lib.Obs()
        self._obs_ref = ctypes.byref(self._obs)
        # the fast path: two arguments in, the session's own observation read
        # as 6 doubles + 1 unsigned by one struct.unpack_from on its memory
        self._step1 = lib.lev_session_step_fast
        self._stepn = lib.lev_session_step_n
        p = lib.lev_session_obs(self._handle)
        self._obs_mem = (ctypes.c_char * ctypes.sizeof(_lib.Obs)).from_address(
            ctypes.addressof(p.contents))
        self._unpack = struct.Struct("=6dI").unpack_from
        self._state_buf = (ctypes.c_double * STATE_DIM)()
        f = _lib.Facts()
        lib.lev_session_facts(self._handle, ctypes.byref(f))
        self._facts = f
        self._linear = _lib.linear_model(f)
        self._left = lib.lev_session_steps_left(self._handle)
        self._status = _lib.RUNNING
        self._message = None

    # ---- facts (read-only) ---------------------------------------------------
    dt = property(lambda self: self._facts.dt, doc="s, the step")
    duration = property(lambda self: self._facts.duration, doc="s, the run's length")
    v_max = property(lambda self: self._facts.v_max, doc="V, the highest voltage applied")
    i_max = property(lambda self: self._facts.i_max, doc="A, the driver's current limit (0: none)")
    hover_voltage = property(lambda self: self._facts.hover_voltage,
                             doc="V, the voltage that holds the sphere still (any height)")
    hover_omega = property(lambda self: self._facts.hover_omega, doc="rad/s, the fan at hover")
    tube_length = property(lambda self: self._facts.tube_length, doc="m")
    tube_radius = property(lambda self: self._facts.tube_radius, doc="m, inner")
    sphere_radius = property(lambda self: self._facts.sphere_radius, doc="m")
    sphere_mass = property(lambda self: self._facts.sphere_mass, doc="kg")
    travel = property(lambda self: self._facts.travel,
                      doc="m, the highest the lowest point can be (tube_length - diameter)")
    total_steps = property(lambda self: self._facts.steps, doc="steps of the whole run")
    scene = property(lambda self: self._scene, doc="the scene file (absolute path)")

    @property
    def linear_model(self):
        """The linear model `levitator analyze` prints (the Jacobian about
        hover): {"A" (4 x 4), "B" (4 x 2), "C" (1 x 4), "D" (1 x 2) as nested
        lists, "state": ["i_a", "omega", "y", "vy"] (deviations from hover
        but y, vy absolute), "inputs": ["voltage", "gravity"], "output": "y"}.
        numpy.array(sim.linear_model["A"]) gives the matrix."""
        return json.loads(json.dumps(self._linear))   # a copy: facts stay read-only

    # ---- the lifecycle ---------------------------------------------------------
    def _h(self):
        h = self._handle
        if h is None:
            raise ClosedError("levitator: the simulation is closed")
        return h

    def _message_now(self):
        return self._lib.lev_session_error(self._handle).decode(errors="replace")

    def _after_reset(self):
        self._left = self._lib.lev_session_steps_left(self._handle)
        self._status = self._lib.lev_session_status(self._handle)
        self._message = None

    def reset(self, seed=None, initial=None):
        """Back to t = 0; returns the first observation.  seed (int) replaces
        the scene's for this run (disturbance and sensor noise); initial sets
        the height (m), speed (m/s) and fan speed (rad/s, the motor current
        then in steady state): (y, vy, omega) or a dict {"y"/"height",
        "vy"/"speed", "omega"/"fan_speed"}, None for the scene's.  A later
        reset() without them goes back to the scene's own."""
        ini = _initial_array(initial)
        if seed is not None:
            seed = int(seed)
            if not 0 <= seed < 1 << 64:
                raise ValueError("levitator: seed %d: must be within [0, 2^64)" % seed)
        with self._lock:
            h = self._h()
            rc = self._lib.lev_session_reset_with(h, seed is not None, seed or 0, ini,
                                                  self._obs_ref, self._err,
                                                  ctypes.sizeof(self._err))
            if rc != 0:
                msg = self._err.value.decode(errors="replace")
                self._after_reset()
                if "initial" in msg:
                    raise ValueError(msg)
                raise SimulationError(msg)
            self._after_reset()
            o = self._obs
            return Observation(o.t, o.y, o.vy, o.omega, o.i_a, o.v, o.contacts)

    def step(self, volts=None, n=1):
        """Hold `volts` (V; None: the scene's own input, or its built-in
        PID/LQR) for n steps of dt, in one call into C; returns the
        observation after the last.  The simulator clamps the voltage to
        [0, v_max] and applies i_max.  The end of the run and a blow-up are
        not exceptions: they set `done` (and `reason`: "end" or "blow-up",
        `message` the simulator's words), and step returns the last
        observation.  Stepping again when done raises (EndOfRun,
        SimulationError): reset() first."""
        with self._lock:
            h = self._handle
            if h is None or self._status:
                self._refuse()
            v = _NAN if volts is None else float(volts)
            if n == 1:
                if self._step1(h, v) == 0:
                    self._left -= 1
                    if self._left <= 0:
                        self._status = _lib.ENDED
                    return Observation(*self._unpack(self._obs_mem))
                k = 0
            else:
                n = int(n)
                if n < 1:
                    raise ValueError("levitator: n = %d steps: must be >= 1" % n)
                k = self._stepn(h, v, n)
                self._left -= k
                if k == n:
                    if self._left <= 0:
                        self._status = _lib.ENDED
                    return Observation(*self._unpack(self._obs_mem))
            status = self._lib.lev_session_status(h)
            msg = self._message_now()
            if status == _lib.RUNNING:   # refused before stepping: misuse
                raise Error(msg)
            self._status = status
            self._left = self._lib.lev_session_steps_left(h)
            self._message = msg if status == _lib.FAILED else None
            return Observation(*self._unpack(self._obs_mem))

    def _refuse(self):
        self._h()
        if self._status == _lib.ENDED:
            raise EndOfRun("%s: step after the end of the run (t = %g s, duration %g s): "
                           "reset() first" % (self._scene, self.duration, self.duration))
        raise SimulationError("%s: the simulation failed (%s); reset() first"
                              % (self._scene, self._message))

    @property
    def done(self):
        """True once the run has reached its duration or blown up."""
        return self._status != _lib.RUNNING

    @property
    def reason(self):
        """None while running, "end" at the scene's duration, "blow-up" after
        a numerical blow-up (see `message`)."""
        return {_lib.RUNNING: None, _lib.ENDED: "end", _lib.FAILED: "blow-up"}[self._status]

    @property
    def message(self):
        """The simulator's message of a blow-up (None otherwise)."""
        return self._message

    @property
    def steps_left(self):
        """Steps until the scene's duration."""
        with self._lock:
            return self._lib.lev_session_steps_left(self._h())

    @property
    def state(self):
        """The full state now (a State; see its doc)."""
        with self._lock:
            self._lib.lev_session_state(self._h(), self._state_buf)
            return State(self._state_buf)

    def state_array(self):
        """The full state as a flat array in STATE_FIELDS order (numpy when present)."""
        with self._lock:
            self._lib.lev_session_state(self._h(), self._state_buf)
            if np is not None:
                return np.array(self._state_buf, dtype=np.float64)
            return list(self._state_buf)

    def summary(self):
        """The run summary so far as a dict: the JSON object of
        `levitator run --summary` (y statistics, contacts, saturation, a trace
        of at most 200 points, and for a scene with set-points the step
        metrics of each under "control", as the CLI writes them)."""
        with self._lock:
            p = self._lib.lev_session_summary_json(self._h())
            if not p:
                raise MemoryError("levitator: summary")
            try:
                return json.loads(ctypes.string_at(p).decode())
            finally:
                self._lib.lev_session_free(p)

    def render(self, format=None):
        """The current state drawn with the scene's render block (size, camera,
        HUD), loading levitator-render.so on first use as the CLI does.
        Returns an RGB image: a numpy array (height, width, 3) of uint8 when
        numpy is present and format is None or "numpy", else a Frame
        (format "bytes": width, height, data)."""
        with self._lock:
            return _render_session(self._lib, self._h(), format)

    # ---- copies ---------------------------------------------------------------
    def save_state(self):
        """Everything that changes while the run goes on, as bytes (the same
        build of the library only): load_state() of it, here or in another
        Simulation of the same scene, continues bit for bit as this one would."""
        with self._lock:
            h = self._h()
            if self._status == _lib.FAILED:
                raise SimulationError("levitator: the simulation failed; reset() before "
                                      "saving its state")
            n = self._lib.lev_session_state_size(h)
            buf = ctypes.create_string_buffer(n)
            if self._lib.lev_session_save(h, buf, n, self._err, ctypes.sizeof(self._err)) != 0:
                raise SimulationError(self._err.value.decode(errors="replace"))
            return buf.raw

    def load_state(self, data):
        """Restore a state from save_state()."""
        data = bytes(data)
        with self._lock:
            h = self._h()
            buf = ctypes.create_string_buffer(data, len(data))
            if self._lib.lev_session_load(h, buf, len(data), self._err,
                                          ctypes.sizeof(self._err)) != 0:
                raise SimulationError(self._err.value.decode(errors="replace"))
            self._after_reset()

    def __deepcopy__(self, memo):
        other = Simulation(self._scene, set=self._set)
        other.load_state(self.save_state())
        return other

    def __copy__(self):
        return self.__deepcopy__({})

    def __getstate__(self):
        return {"scene": self._scene, "set": self._set, "state": self.save_state()}

    def __setstate__(self, d):
        self.__init__(d["scene"], set=d["set"])
        self.load_state(d["state"])

