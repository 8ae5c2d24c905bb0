team: Example
params:
  gain: 2.0
roles:
  chase: {move: toward(ball), kick: can_kick}
assign:
  - chase: {rest: true}
