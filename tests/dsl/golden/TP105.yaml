team: Example
let:
  fast: if ball < 0.3 then 1 else 0.5
roles:
  chase: {move: toward(ball), speed: fast}
assign:
  - chase: {rest: true}
