# expect: :3: fan.model: must be paper or gap_flow (got venturi)
fan:
  model: venturi
