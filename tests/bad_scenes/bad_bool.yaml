# expect: :3: sensor.tachometer: must be true or false (got yes)
sensor:
  tachometer: yes
