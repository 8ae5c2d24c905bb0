# a team for the scenario examples
team: Chaser
roles:
  chase: {move: toward(ball), kick: can_kick}
assign:
  - chase: {rest: true}
