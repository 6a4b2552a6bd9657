"""levitator: step the pneumatic levitator simulation from Python.

Standard library only: ctypes over liblevitator.so (levitator/session.h).

    import levitator
    sim = levitator.Simulation("scenes/hover.yaml", set={"duration": 30, "initial.y": 0.1})
    obs = sim.reset()          # obs.t, obs.y, obs.vy, obs.omega, obs.i_a, obs.v, obs.contacts
    obs = sim.step(3.2)        # hold 3.2 V for one dt; the new observation
    sim.dt                     # s
    sim.summary()              # the run summary so far, as `levitator run --summary`

You are the controller: the scene's input is ignored.  The simulator clamps
the voltage to [0, motor.v_max] and applies motor.i_max, as for any input;
obs.v is the voltage it applied over the step that just ended.  A run of
the same scene with input.type csv (interp: hold) of the same voltages
gives the same numbers bit for bit.

The library is found as LEVITATOR_LIB (a path), else build/liblevitator.so
of the source tree this package sits in, else the installed one (PREFIX/lib
beside PREFIX/lib/python3.X/dist-packages, then the dynamic loader's search).
"""
import ctypes
import json
import os
import struct

__all__ = ["Simulation", "Observation", "Error", "SceneError", "SimulationError",
           "EndOfRun", "library_path"]


class Error(Exception):
    """Anything levitator refuses or fails at."""


class SceneError(Error, ValueError):
    """A bad scene or override: the message is the loader's FILE:LINE: KEY: what is wrong."""


class SimulationError(Error, RuntimeError):
    """A runtime failure (numerical blow-up): reset() before stepping again."""


class EndOfRun(Error):
    """step() after the scene's duration."""


class _Obs(ctypes.Structure):
    _fields_ = [("t", ctypes.c_double), ("y", ctypes.c_double), ("vy", ctypes.c_double),
                ("omega", ctypes.c_double), ("i_a", ctypes.c_double), ("v", ctypes.c_double),
                ("contacts", ctypes.c_uint)]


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


def library_path():
    """The liblevitator.so this package loads (see the module's doc)."""
    env = os.environ.get("LEVITATOR_LIB")
    if env:
        return env
    here = os.path.dirname(os.path.abspath(__file__))
    tree = os.path.join(here, "..", "..", "build", "liblevitator.so")
    if os.path.exists(tree):
        return os.path.normpath(tree)
    # installed: PREFIX/lib/python3.X/dist-packages/levitator -> PREFIX/lib
    libdir = os.path.normpath(os.path.join(here, "..", "..", ".."))
    for name in ("liblevitator.so", "liblevitator.so.0"):
        if os.path.exists(os.path.join(libdir, name)):
            return os.path.join(libdir, name)
    for name in ("liblevitator.so.0", "liblevitator.so"):
        try:
            ctypes.CDLL(name)
            return name
        except OSError:
            pass
    raise Error("levitator: cannot find liblevitator.so (set LEVITATOR_LIB, build the tree "
                "with make, or make install)")


_lib = None


def _load():
    global _lib
    if _lib is not None:
        return _lib
    lib = ctypes.CDLL(library_path())
    P, D, C, S = ctypes.c_void_p, ctypes.c_double, ctypes.c_char_p, ctypes.c_size_t
    lib.lev_session_open.restype = P
    lib.lev_session_open.argtypes = [C, ctypes.POINTER(C), ctypes.c_int, C, S]
    lib.lev_session_reset.restype = ctypes.c_int
    lib.lev_session_reset.argtypes = [P, ctypes.POINTER(_Obs), C, S]
    lib.lev_session_step.restype = ctypes.c_int
    lib.lev_session_step.argtypes = [P, D, ctypes.POINTER(_Obs), C, S]
    lib.lev_session_dt.restype = D
    lib.lev_session_dt.argtypes = [P]
    lib.lev_session_duration.restype = D
    lib.lev_session_duration.argtypes = [P]
    lib.lev_session_steps_left.restype = ctypes.c_long
    lib.lev_session_steps_left.argtypes = [P]
    lib.lev_session_step_fast.restype = ctypes.c_int
    lib.lev_session_step_fast.argtypes = [P, D]
    lib.lev_session_obs.restype = ctypes.POINTER(_Obs)
    lib.lev_session_obs.argtypes = [P]
    lib.lev_session_error.restype = C
    lib.lev_session_error.argtypes = [P]
    lib.lev_session_summary_json.restype = P
    lib.lev_session_summary_json.argtypes = [P]
    lib.lev_session_free.restype = None
    lib.lev_session_free.argtypes = [P]
    lib.lev_session_close.restype = None
    lib.lev_session_close.argtypes = [P]
    _lib = lib
    return lib


def _yaml_value(v):
    """A Python value as the YAML text of an override (run --set KEY=VALUE)."""
    if v is True:
        return "true"
    if v is False:
        return "false"
    if isinstance(v, (int, float)):
        return repr(v)          # round-trips: the scene gets this very double
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_yaml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join("%s: %s" % (k, _yaml_value(x)) for k, x in v.items()) + "}"
    return str(v)


class Simulation:
    """One scene, stepped by you.  `set` maps dotted keys to values, as
    `levitator run --set KEY=VALUE` (applied after the file)."""

    def __init__(self, scene, set=None):
        lib = _load()
        self._lib = lib
        self._handle = None
        sets = ["%s=%s" % (k, _yaml_value(v)) for k, v in (set or {}).items()]
        arr = (ctypes.c_char_p * max(1, len(sets)))(*[s.encode() for s in sets])
        self._err = ctypes.create_string_buffer(2048)
        h = lib.lev_session_open(os.fsencode(scene), arr, len(sets), self._err,
                                 ctypes.sizeof(self._err))
        if not h:
            raise SceneError(self._err.value.decode(errors="replace"))
        self._handle = ctypes.c_void_p(h)
        self._obs = _Obs()
        self._obs_ref = ctypes.byref(self._obs)
        # the fast path: two arguments in, the session's own observation read
        # as 6 doubles + 1 unsigned by one struct.unpack_from on its memory
        self._step = lib.lev_session_step_fast
        p = lib.lev_session_obs(self._handle)
        self._obs_mem = (ctypes.c_char * ctypes.sizeof(_Obs)).from_address(
            ctypes.addressof(p.contents))
        self._unpack = struct.Struct("=6dI").unpack_from
        self.dt = lib.lev_session_dt(self._handle)
        self.duration = lib.lev_session_duration(self._handle)

    def _observation(self):
        o = self._obs
        return Observation(o.t, o.y, o.vy, o.omega, o.i_a, o.v, o.contacts)

    def reset(self):
        """Back to t = 0; returns the first observation."""
        if self._lib.lev_session_reset(self._handle, self._obs_ref, self._err,
                                       ctypes.sizeof(self._err)) != 0:
            raise SimulationError(self._err.value.decode(errors="replace"))
        return self._observation()

    def step(self, volts):
        """Hold `volts` (V) for one dt; returns the new observation."""
        if self._step(self._handle, volts):
            msg = self._lib.lev_session_error(self._handle).decode(errors="replace")
            if "after the end of the run" in msg:
                raise EndOfRun(msg)
            raise SimulationError(msg)
        return Observation(*self._unpack(self._obs_mem))

    def summary(self):
        """The run summary so far as a dict: the JSON object of
        `levitator run --summary` (y statistics, contacts, saturation, a trace
        of at most 200 points; "control" is None, you being the controller)."""
        p = self._lib.lev_session_summary_json(self._handle)
        if not p:
            raise MemoryError("levitator: summary")
        try:
            return json.loads(ctypes.string_at(p).decode())
        finally:
            self._lib.lev_session_free(p)

    @property
    def steps_left(self):
        """Steps until the scene's duration."""
        return self._lib.lev_session_steps_left(self._handle)

    def close(self):
        if self._handle:
            self._lib.lev_session_close(self._handle)
            self._handle = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass
