team: Example
roles:
  chase: {move: toward(ball), kik: can_kick}
assign:
  - chase: {rest: true}
