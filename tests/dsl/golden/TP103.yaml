team: Example
let:
  fast: dist(ball, opp_goal)
roles:
  chase: {move: toward(ball), speed: fast}
assign:
  - chase: {rest: true}
