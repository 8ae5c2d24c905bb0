team: Example
roles:
  chase: {move: toward(ball)}
  keeper: {use: guard}
assign:
  - keeper: {player: 0}
  - chase: {rest: true}
