team: Example
roles:
  chase: {move: toward(ball)}
  guard: {move: toward(own_goal)}
assign:
  - chase: {rest: true}
