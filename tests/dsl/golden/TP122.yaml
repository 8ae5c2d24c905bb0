team: Example
let:
  stuck: held_for(count(opponents, prev(dist(it)) < 0.1) > 0)
roles:
  chase: {move: toward(ball), speed: stuck}
assign:
  - chase: {rest: true}
