team: Example
let:
  cost: dist(ball)
broadcast: [cots]
roles:
  chase: {move: toward(ball)}
  wait: {move: toward(own_goal)}
assign:
  - chase: {lowest: cost}
  - wait: {rest: true}
