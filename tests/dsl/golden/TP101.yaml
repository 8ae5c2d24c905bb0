team: Example
let:
  fast: dist(bal) / 2
roles:
  chase: {move: toward(ball), speed: fast}
assign:
  - chase: {rest: true}
