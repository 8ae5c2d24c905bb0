team: Example
let:
  fast: distance(ball)
roles:
  chase: {move: toward(ball), speed: fast}
assign:
  - chase: {rest: true}
