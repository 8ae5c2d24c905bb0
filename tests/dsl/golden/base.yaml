# a base for the examples that extend one
roles:
  chase: {move: toward(ball), kick: can_kick}
  support: {move: toward(own_goal)}
assign:
  - chase: {closest: ball}
  - support: {rest: true}
