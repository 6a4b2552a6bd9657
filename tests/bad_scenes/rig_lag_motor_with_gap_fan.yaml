# expect: :4: motor.model: fan.model gap_flow with motor.model lag: the lag actuator's state is an air speed (m/s), read only by fan.model airspeed, and that law needs it: use fan.model airspeed with motor.model lag, or neither
preset: balltube_tud
motor:
  model: lag
