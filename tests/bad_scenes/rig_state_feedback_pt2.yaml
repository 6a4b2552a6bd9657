# expect: :4: input.type: state_feedback is designed on the DC motor (motor.model dc); motor.model pt2 is not supported: use input.type pid
preset: balltube_tud
input:
  type: state_feedback
  q: [0, 0, 100, 1]
  setpoints: [[0, 0.3]]
