team: Example
let:
  fast: dist(avoid(teammates, sphere=1.0, safty=0.16))
roles:
  chase: {move: toward(ball), speed: fast}
assign:
  - chase: {rest: true}
