# expect: :3: fan.model: must be paper, gap_flow or airspeed (got venturi)
fan:
  model: venturi
