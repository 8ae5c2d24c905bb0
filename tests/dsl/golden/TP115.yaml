team: Example
let:
  fast: dist(it)
roles:
  chase: {move: toward(ball), speed: fast}
assign:
  - chase: {rest: true}
