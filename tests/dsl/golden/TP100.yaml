team: Example
let:
  fast: if dist(ball) < 0.3 then 1
roles:
  chase: {move: toward(ball), speed: fast}
assign:
  - chase: {rest: true}
