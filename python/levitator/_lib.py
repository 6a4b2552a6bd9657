"""The C library behind the package: finding and loading liblevitator.so,
the foreign functions' prototypes (levitator/session.h), the exceptions,
the checks on what goes into C (NUL characters, overrides), and the
lifecycle of the objects that own a C handle (Handle).

Only functions marked LEV_API in include/levitator/*.h are called."""
import ctypes
import os
import threading

__all__ = ["Error", "SceneError", "SimulationError", "EndOfRun", "ClosedError",
           "library_path", "load", "encode", "overrides", "Facts", "Handle", "STATE_FIELDS",
           "STATE_DIM", "RUNNING", "ENDED", "FAILED", "RESET"]


class Error(Exception):
    """Anything levitator refuses or fails at."""


class SceneError(Error, ValueError):
    """A bad scene or override: the message is the loader's FILE:LINE: KEY: what is wrong."""


class SimulationError(Error, RuntimeError):
    """Stepping a simulation that failed (numerical blow-up) without reset() first,
    or a state that cannot be saved or loaded."""


class EndOfRun(Error):
    """step() after the scene's duration (reset() first)."""


class ClosedError(Error, ValueError):
    """Any call on a simulation after close()."""


class Handle:
    """The lifecycle of an object that owns a C handle: self._handle (None
    once closed), self._lock, self._lib, and _FREE, the name of the library
    function that frees the handle.  close() (twice: nothing), `closed`,
    `with`, and the handle freed when the object is collected."""
    _FREE = None

    def _free(self):
        if getattr(self, "_handle", None):
            getattr(self._lib, self._FREE)(self._handle)
            self._handle = None

    def close(self):
        """Free the simulation(s); every later call raises ClosedError."""
        with self._lock:
            self._free()

    @property
    def closed(self):
        return self._handle is None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        try:
            self._free()
        except Exception:
            pass


# lev_session_state's order (levitator/session.h, LEV_ST_*)
STATE_FIELDS = ("t", "x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "omega", "i_a", "v",
                "y_meas", "setpoint", "contacts", "sat_voltage", "sat_current")
STATE_DIM = len(STATE_FIELDS)
RUNNING, ENDED, FAILED, RESET = 0, 1, 2, 3


class Facts(ctypes.Structure):
    """LevSessionFacts (levitator/session.h)."""
    _fields_ = [(name, ctypes.c_double) for name in (
        "dt", "duration", "v_max", "i_max", "hover_voltage", "hover_omega", "hover_current",
        "tube_length", "tube_radius", "sphere_radius", "sphere_mass", "travel")] + [
        ("steps", ctypes.c_long), ("A", ctypes.c_double * 16), ("B", ctypes.c_double * 8),
        ("C", ctypes.c_double * 4), ("D", ctypes.c_double * 2)]


class Obs(ctypes.Structure):
    """LevObs (levitator/session.h)."""
    _fields_ = [("t", ctypes.c_double), ("y", ctypes.c_double), ("vy", ctypes.c_double),
                ("omega", ctypes.c_double), ("i_a", ctypes.c_double), ("v", ctypes.c_double),
                ("contacts", ctypes.c_uint)]


def library_path():
    """The liblevitator.so this package loads: LEVITATOR_LIB (a path), else
    build/liblevitator.so of the source tree the package sits in, else the
    installed one (PREFIX/lib beside PREFIX/lib/python3.X/dist-packages, then
    the dynamic loader's search)."""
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


def data_path(*parts):
    """A file of the project's data (scenes/...): the source tree's, else the
    installed PREFIX/share/levitator."""
    here = os.path.dirname(os.path.abspath(__file__))
    for root in (os.path.join(here, "..", ".."),
                 os.path.join(here, "..", "..", "..", "..", "share", "levitator"),
                 "/usr/local/share/levitator", "/usr/share/levitator"):
        p = os.path.normpath(os.path.join(root, *parts))
        if os.path.exists(p):
            return p
    return os.path.join(*parts)


_lib = None
_load_lock = threading.Lock()


def _prototypes(lib):
    P, D, C, S, I, L = (ctypes.c_void_p, ctypes.c_double, ctypes.c_char_p, ctypes.c_size_t,
                        ctypes.c_int, ctypes.c_long)
    U64, U8P = ctypes.c_uint64, ctypes.POINTER(ctypes.c_uint8)
    DP = ctypes.POINTER(ctypes.c_double)
    protos = {
        "lev_session_open": (P, [C, ctypes.POINTER(C), I, C, S]),
        "lev_session_reset": (I, [P, ctypes.POINTER(Obs), C, S]),
        "lev_session_reset_with": (I, [P, I, U64, DP, ctypes.POINTER(Obs), C, S]),
        "lev_session_step": (I, [P, D, ctypes.POINTER(Obs), C, S]),
        "lev_session_step_fast": (I, [P, D]),
        "lev_session_step_n": (L, [P, D, L]),
        "lev_session_status": (I, [P]),
        "lev_session_state": (None, [P, DP]),
        "lev_session_facts": (I, [P, ctypes.POINTER(Facts)]),
        "lev_session_render": (I, [P, ctypes.POINTER(ctypes.c_void_p), ctypes.POINTER(I),
                                   ctypes.POINTER(I)]),
        "lev_session_obs": (ctypes.POINTER(Obs), [P]),
        "lev_session_error": (C, [P]),
        "lev_session_dt": (D, [P]),
        "lev_session_duration": (D, [P]),
        "lev_session_steps_left": (L, [P]),
        "lev_session_summary_json": (P, [P]),
        "lev_session_state_size": (S, [P]),
        "lev_session_save": (I, [P, P, S, C, S]),
        "lev_session_load": (I, [P, P, S, C, S]),
        "lev_session_free": (None, [P]),
        "lev_session_close": (None, [P]),
        "lev_vec_seed": (U64, [U64, U64, U64]),
        "lev_vec_open": (P, [C, ctypes.POINTER(C), I, I, U64, C, S]),
        "lev_vec_size": (I, [P]),
        "lev_vec_session": (P, [P, I]),
        "lev_vec_reset": (I, [P, I, DP, DP, C, S]),
        "lev_vec_reseed": (None, [P, U64]),
        "lev_vec_step": (I, [P, DP, L, U8P, DP, I, DP, U8P]),
        "lev_vec_error": (C, [P, I]),
        "lev_vec_close": (None, [P]),
    }
    for name, (res, args) in protos.items():
        f = getattr(lib, name)
        f.restype = res
        f.argtypes = args


def load():
    """The loaded library (once per process, thread-safe)."""
    global _lib
    if _lib is None:
        with _load_lock:
            if _lib is None:
                lib = ctypes.CDLL(library_path())
                _prototypes(lib)
                _lib = lib
    return _lib


def encode(text, what):
    """text (str, bytes or a path) as bytes for C; ValueError on a NUL character
    (C would silently cut the string there)."""
    b = os.fsencode(text) if not isinstance(text, bytes) else text
    if b"\0" in b:
        raise ValueError("levitator: %s contains a NUL character: %r" % (what, text))
    return b


def yaml_value(v):
    """A Python value as the YAML text of an override (run --set KEY=VALUE)."""
    if v is True:
        return "true"
    if v is False:
        return "false"
    if isinstance(v, (int, float)):
        return repr(v)          # round-trips: the scene gets this very double
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(yaml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join("%s: %s" % (k, yaml_value(x)) for k, x in v.items()) + "}"
    return str(v)


def overrides(set):
    """The `set` mapping as (C array of "key=value", count); NUL refused."""
    sets = [encode("%s=%s" % (k, yaml_value(v)), "the override %r" % (k,))
            for k, v in (set or {}).items()]
    arr = (ctypes.c_char_p * max(1, len(sets)))(*sets)
    return arr, len(sets)


def linear_model(f):
    """The facts' linear model as nested lists (see Simulation.linear_model)."""
    return {"state": ["i_a", "omega", "y", "vy"], "inputs": ["voltage", "gravity"],
            "output": "y",
            "A": [[f.A[4 * r + c] for c in range(4)] for r in range(4)],
            "B": [[f.B[2 * r + c] for c in range(2)] for r in range(4)],
            "C": [[f.C[c] for c in range(4)]],
            "D": [[f.D[0], f.D[1]]]}


try:   # numpy where Debian's python3-numpy is installed; the array module otherwise
    import numpy as np
except ImportError:   # pragma: no cover - exercised where numpy is absent
    np = None
