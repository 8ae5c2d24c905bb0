team: Example
let:
  spare: dist(ball)
roles:
  chase: {move: toward(ball), kick: can_kick}
assign:
  - chase: {rest: true}
