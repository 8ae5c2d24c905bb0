team: Example
let:
  a: b + 1
  b: a * 2
roles:
  chase: {move: toward(ball), speed: a}
assign:
  - chase: {rest: true}
