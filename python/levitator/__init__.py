"""levitator: step the pneumatic levitator simulation from Python.

Standard library only (numpy used when present): ctypes over liblevitator.so
(levitator/session.h).

    import levitator
    sim = levitator.Simulation("scenes/hover.yaml", set={"duration": 30, "initial.y": 0.1})
    obs = sim.reset(seed=1, initial={"y": 0.2})   # obs.t, .y, .vy, .omega, .i_a, .v, .contacts
    obs = sim.step(3.2)        # hold 3.2 V for one dt; the new observation
    obs = sim.step(3.2, n=10)  # ten steps in one call
    sim.state                  # everything: x, y, z, velocities, spin, sensor reading, set-point ...
    sim.dt, sim.v_max, sim.hover_voltage, sim.linear_model
    sim.done, sim.reason       # at the end of the run / after a blow-up
    sim.summary()              # the run summary so far, as `levitator run --summary`
    blob = sim.save_state(); sim.load_state(blob)   # also copy.deepcopy and pickle
    frame = sim.render()       # RGB image (numpy array when numpy is present)

    vec = levitator.VecSimulation("scenes/hover.yaml", 256, seed=1, autoreset=True)
    obs, status = vec.step([3.2] * 256)           # 256 simulations, one call

    import levitator.gym       # HoverEnv, HoverVecEnv (Gymnasium 1.x API)

You are the controller: the scene's input is ignored unless you pass no
voltage (None: the scene's own input or built-in controller).  The
simulator clamps the voltage to [0, motor.v_max] and applies motor.i_max,
as for any input; obs.v is the voltage it applied over the step that just
ended.  A run of the same scene with input.type csv (interp: hold) of the
same voltages gives the same numbers bit for bit.

The library is found as LEVITATOR_LIB (a path), else build/liblevitator.so
of the source tree this package sits in, else the installed one (PREFIX/lib
beside PREFIX/lib/python3.X/dist-packages, then the dynamic loader's search).
"""
from ._lib import (ClosedError, EndOfRun, Error, SceneError, SimulationError, STATE_DIM,
                   STATE_FIELDS, library_path)
from .sim import Frame, Observation, Simulation, State
from .vec import VecSimulation

__all__ = ["Simulation", "VecSimulation", "Observation", "State", "Frame", "Error",
           "SceneError", "SimulationError", "EndOfRun", "ClosedError", "library_path",
           "STATE_FIELDS", "STATE_DIM"]
