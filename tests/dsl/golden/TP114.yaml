team: Example
params:
  time: 3
roles:
  chase: {move: toward(ball), speed: time / 3}
assign:
  - chase: {rest: true}
