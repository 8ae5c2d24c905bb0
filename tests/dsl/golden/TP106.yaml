team: Example
let:
  fast: dist(ball) + t_dist(ball)
roles:
  chase: {move: toward(ball), speed: fast}
assign:
  - chase: {rest: true}
