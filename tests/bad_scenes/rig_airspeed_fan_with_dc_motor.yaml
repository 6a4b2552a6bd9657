# expect: :3: fan.model: fan.model airspeed with motor.model dc: the lag actuator's state is an air speed (m/s), read only by fan.model airspeed, and that law needs it: use fan.model airspeed with motor.model lag, or neither
fan:
  model: airspeed
