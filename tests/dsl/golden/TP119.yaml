team: Example
roles:
  keeper: {move: toward(own_goal)}
  chase: {move: toward(ball)}
assign:
  - keeper: {rest: true}
  - chase: {closest: ball}
