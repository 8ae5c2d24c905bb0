team: Example
roles:
  keeper: {move: toward(own_goal)}
  chase: {move: toward(ball)}
assign:
  - keeper: {player: 7}
  - chase: {rest: true}
