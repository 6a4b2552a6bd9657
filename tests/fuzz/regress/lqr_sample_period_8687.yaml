# Sth aeed:i_a: hover
input:
  type: state_feedback
  sample_period: 8687   # s
  q: [0, 0, 00100, 100, 10000]   #input.kp rver_speed: 3
  anti_windup: clamp
  setpoints: [[0, 0.2], [8, 0.5], [16, 0.3]]

